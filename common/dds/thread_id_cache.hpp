#pragma once

namespace pf::dds {

// Debian's libfastrtps 2.9.1 is built with assertions on: every received DATA submessage checks
// the owner of the writer proxy's mutex 4-5 times, each with syscall(SYS_gettid). On a machine
// where a syscall is expensive (the project's paravirtualised VMs) syscall entry and exit were
// over half of pf-logger's CPU at 66 000 msg/s (perf), and gettid most of the calls (strace). thread_id_cache.cpp therefore defines syscall() in every executable that
// links pf_dds: SYS_gettid is answered from a per-thread cache, everything else goes to libc.
//
// Linking this symbol is what pulls that object out of the static pf_dds archive; the
// Participant constructor calls it. True when the process's global syscall symbol (the one
// libfastrtps binds to) is this cache; false if something loaded earlier (an LD_PRELOAD) won.
bool thread_id_cache_in_effect();

// For tests that check Fast DDS's calls really land here: from count_thread_id_cache_answers()
// on, thread_id_cache_answers() tells how many gettid requests the cache has answered.
void count_thread_id_cache_answers();
unsigned long long thread_id_cache_answers();

}  // namespace pf::dds
