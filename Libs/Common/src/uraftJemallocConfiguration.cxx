// Compiled into every executable linked with jemalloc (see uraft_executable_defaults), which reads this at start-up.
// LibTorch frees and reallocates megabytes per operation. jemalloc's default hands decayed pages back with
// MADV_DONTNEED, and the kernel faults them in again at the next allocation. Transparent huge pages for its extents,
// where the kernel allows them on request (`madvise`), cut those faults about tenfold. Decayed pages are then left
// lazily freed (MADV_FREE) for 10 s, reused meanwhile without a fault, and returned after: left so for ever, they
// stayed resident and grew with the frames of a sequence (1.4 GB for 240 frames of 256 x 256, 2 to 5 MB a frame at
// 820 x 616), and made the 240-frame command slower, not faster (Docs/Notebook.md, 2026-12-21).
extern "C"
{
  extern const char * malloc_conf;
  const char * malloc_conf = "muzzy_decay_ms:10000,thp:always";
}
