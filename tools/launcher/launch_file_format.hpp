// The launch file format, documented once: this text is both the reference for readers of
// the source and the body of `pf-launch --help`.
#pragma once

namespace pf::launch {

inline constexpr const char* kLaunchFileFormat = R"(LAUNCH FILE FORMAT (YAML)
  name: square-lockstep   # optional; names the default run directory (default: file stem)
  domain: 0               # DDS domain, 0..232, passed as --domain N (CLI --domain overrides)
  vehicle: 1              # optional; passed as --vehicle ID
  vars:                   # defaults for ${var}; CLI --var key=value overrides or adds
    profile: lab
  processes:              # required, non-empty; started in this order, stopped in reverse
    - name: plant         # required, unique, [a-z0-9_-]+; output goes to RUN_DIR/plant.log
      exec: pf-plant      # required; absolute path, or a relative path containing '/'
                          #   (tried against the launch file's directory, then --root),
                          #   or a bare name (tried in pf-launch's own directory, then PATH)
      args: ["--clock", "lockstep", "--profile", "${profile}"]
      config: services/plant/plant.yaml
                          # optional; relative paths tried against the launch file's directory,
                          #   then --root; must exist; passed as --config ABSOLUTE_PATH
      required: true      # default false; when it exits (any status), everything is stopped
      respawn: false      # default false; restart after a non-zero exit or a signal,
      respawn_max: 3      #   at most this many times (default 3), 0.5 s after each exit
      env: {KEY: value}   # optional extra environment (values may use ${var})
      realtime: {fifo_priority: 80, lock_memory: true}
                          # optional, for the control path (controller, vehicle): SCHED_FIFO
                          #   priority 1..99 and mlockall, applied by the process at start to
                          #   itself and every thread it starts (passed as PF_RT_FIFO_PRIORITY,
                          #   PF_RT_LOCK_MEMORY); refused by the system -> one warning, runs on
      stop_timeout_s: 5   # default 5; SIGTERM, then SIGKILL after this many seconds
      pass_common: true   # default true; append --domain N (and --vehicle ID if set)
      host: ground        # with network.hosts: the host it runs on (required there)
  arm: {when: ready, timeout_s: 30}
                          # optional; arm the vehicle once it is ready (realtime stacks, whose
                          #   vehicle rests until an ARM): after every declared process, starts
                          #   one more named 'arm' (log RUN_DIR/arm.log), not required, running
                          #   pf-vehicle-ctl arm --wait-ready TIMEOUT_S --sender pf-launch
                          #   [--domain N [--vehicle ID]] (found like a bare exec name).
                          #   when: required; 'ready' (the only value): as soon as
                          #     pf/vehicle/status says armable, then ARM
                          #   timeout_s: default 30; how long to wait for that
                          #   Its exit never stops the launch; pf-launch logs 'arm: vehicle armed'
                          #   or 'arm: failed (see RUN_DIR/arm.log)', and a failed arm makes the
                          #   exit status 1 (the stack keeps running until it ends as usual).
  network:                # optional; several hosts, one launch file (default: loopback, one host)
    kind: lab             # loopback (default) or lab; may be ${var}
    discovery: ["10.77.0.2:11811"]
                          # lab: the discovery servers, ADDRESS:PORT, server id = position
                          #   (run pf-discovery --id N on the host of entry N; a second entry
                          #   keeps discovery alive when one server is lost)
    hosts: {mocap: 10.77.0.1, ground: 10.77.0.2, vehicle: 10.77.0.3}
                          # NAME: ADDRESS; with hosts, every process (and arm) has host: NAME,
                          #   and pf-launch --host NAME starts only that host's share. On the
                          #   lab network each gets PF_DDS_NETWORK=lab, PF_DDS_ADDRESS (its
                          #   host's address) and PF_DDS_DISCOVERY_SERVERS in its environment.

  Command line of a process: EXEC ARGS... [--config ABS] [--domain N [--vehicle ID]].
  ${name} is replaced in exec, args, config and env values; an unknown name is an error.
  Write $${ for a literal ${ (e.g. in sh -c scripts); any other $ is left as it is.
  Every child gets PF_RUN_DIR=RUN_DIR in its environment and stdin from /dev/null.
  A required process that also has respawn: true is respawned first; it stops the launch
  when it exits 0 or has used up respawn_max.

EXIT STATUS
  0  no process failed (processes stopped by the launcher never count as failed)
  1  a process exited non-zero or died from a signal on its own, or could not start, or the
     vehicle was not armed (arm:)
  2  the command line or the launch file was refused; nothing was started
)";

}  // namespace pf::launch
