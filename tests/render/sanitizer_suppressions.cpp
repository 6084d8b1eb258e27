// What the sanitizer builds must not blame on this project: reports from inside libraries that
// are not instrumented. Their runtimes read these at start (TSan) and at exit (LSan).
// - LSan: OSMesa keeps each context's framebuffer record (about 480 bytes, allocated in
//   OSMesaMakeCurrent) on a global list that OSMesaDestroyContext never frees.
// - TSan: llvmpipe's worker threads, FFmpeg's frame threads (decoding in the video tests) and
//   LLVM's JIT synchronise through primitives TSan cannot see (Mesa's futexes, atomics in
//   uninstrumented code), so it reports races between those libraries' own threads; GDAL (under
//   OpenCV's imgcodecs) takes its own locks in an order TSan flags.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }
extern "C" const char* __tsan_default_suppressions() {
  return "race:libOSMesa.so\n"
         "race:libLLVM-15.so\n"
         "race:libavcodec.so\n"
         "race:libavutil.so\n"
         "deadlock:libgdal.so\n";
}
