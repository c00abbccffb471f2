# services are added here as they land
