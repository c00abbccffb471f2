# owned by its component; filled in by its author
