// Placeholder so the library has a translation unit; removed once bench/sim has sources.
namespace rappids::sim_detail { int placeholder() { return 0; } }
