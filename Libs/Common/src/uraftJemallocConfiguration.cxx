// Compiled into every executable linked with jemalloc (see uraft_executable_defaults), which reads this at start-up.
// LibTorch frees and reallocates megabytes per operation. jemalloc's default hands decayed pages back with
// MADV_DONTNEED, and the kernel faults them in again at the next allocation: 1.3 million page faults and twice the
// time for a 240-frame sequence. Left lazily freed (MADV_FREE) instead, they are reused without a fault while the
// kernel can still reclaim them under memory pressure. (Never decaying at all also avoids the faults but let
// training, whose tensor sizes vary, grow by 60 MB a step.) Transparent huge pages for its extents, where the kernel
// allows them on request (`madvise`), cut the remaining faults 15-fold and a 240-frame sequence by about a tenth.
extern "C"
{
  extern const char * malloc_conf;
  const char * malloc_conf = "muzzy_decay_ms:-1,thp:always";
}
