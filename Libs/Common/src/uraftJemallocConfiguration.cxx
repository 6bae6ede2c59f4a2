// Compiled into every executable linked with jemalloc (see uraft_executable_defaults), which reads this at start-up.
// LibTorch frees and reallocates megabytes per operation; jemalloc's default return of freed pages to the system
// made the kernel fault them back in constantly (1.3 million page faults and twice the time for a 240-frame
// sequence). Keeping them costs nothing beyond the process's peak, which is reached anyway.
extern "C"
{
  extern const char * malloc_conf;
  const char * malloc_conf = "dirty_decay_ms:-1,muzzy_decay_ms:-1";
}
