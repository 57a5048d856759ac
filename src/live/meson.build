# live: live mode: the real-time loop, the rig backends, the log, the
# monitor, the protocol, identification. Links only the layer below it
# (analysis) and outside libraries.
fs_live_sources = files(
  'identify.c',
  'interlock.c',
  'live.c',
  'livelog.c',
  'monitor.c',
  'proto.c',
  'rig.c',
  'rig_replay.c',
  'rig_sim.c',
  'rig_udp.c',
  'rigsrv.c',
  'ring.c',
  'rt.c',
)
fs_live_deps = [fs_analysis_dep, nlopt_headers, zlib_dep, threads_dep, m_dep]
fs_live_lib = static_library('fs_live', fs_live_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_live_deps)
fs_live_dep = declare_dependency(link_with : fs_live_lib,
  include_directories : fs_src_inc, dependencies : fs_live_deps)
fs_layers += {'live' : [fs_live_lib, fs_live_deps]}
