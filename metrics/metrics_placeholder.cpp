// Placeholder so the library has a translation unit; removed once metrics/ has sources.
namespace rappids::metrics_detail { int placeholder() { return 0; } }
