// The one reader of JSON-lines record files (metrics/record_lines.hpp):
// plain and gzip give the same records (gzip told by content, not name),
// lines longer than a read chunk, torn last lines dropped and repaired,
// errors naming file:line, the key filter (exact keys, unwanted lines not
// parsed, first record of a key, missing keys), missing files, and the
// committed paper records against an independent whole-file parse.
#include <gtest/gtest.h>

#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <functional>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "metrics/record_lines.hpp"

namespace rappids {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("rappids_record_lines_" + std::to_string(getpid()) + "_" + name);
}

fs::path write_plain(const std::string& name, const std::string& text) {
  const fs::path p = temp_path(name);
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
  return p;
}

fs::path write_gzip(const std::string& name, const std::string& text) {
  const fs::path p = temp_path(name);
  gzFile f = gzopen(p.c_str(), "wb");
  if (!f) throw std::runtime_error("gzopen failed");
  if (!text.empty() && gzwrite(f, text.data(), static_cast<unsigned>(text.size())) != static_cast<int>(text.size()))
    throw std::runtime_error("gzwrite failed");
  gzclose(f);
  return p;
}

std::string gunzip_file(const fs::path& path) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("gzopen failed");
  std::string out;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  gzclose(f);
  return out;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

json record(const std::string& key, int value, std::size_t padding = 0) {
  return json{{"key", key}, {"value", value}, {"zpad", std::string(padding, 'x')}};
}

// Three records, the middle one longer than two read chunks (64 KiB), and a blank line.
std::string three_records() {
  return record("a/s1/e0/x", 1).dump() + "\n" + record("a/s1/e0/y", 2, 200000).dump() + "\n\n" +
         record("b/s2/e1/x", 3).dump() + "\n";
}

TEST(RecordLines, PlainAndGzipGiveTheSameRecordsWhateverTheName) {
  const std::string text = three_records();
  const fs::path plain = write_plain("same.jsonl", text);
  const fs::path gz = write_gzip("same.jsonl.gz", text);
  const fs::path gz_unnamed = write_gzip("same_gz.jsonl", text);  // gzip content, plain name
  const auto a = read_record_lines(plain);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], record("a/s1/e0/x", 1));
  EXPECT_EQ(a[1], record("a/s1/e0/y", 2, 200000));
  EXPECT_EQ(a[2], record("b/s2/e1/x", 3));
  EXPECT_EQ(read_record_lines(gz), a);
  EXPECT_EQ(read_record_lines(gz_unnamed), a);
  std::vector<std::size_t> lines;
  for_each_record_line(gz, {}, [&](json&&, std::size_t line) { lines.push_back(line); });
  EXPECT_EQ(lines, (std::vector<std::size_t>{1, 2, 4}));  // the blank line counts
  EXPECT_TRUE(read_record_lines(write_plain("empty.jsonl", "")).empty());
  EXPECT_TRUE(read_record_lines(write_gzip("empty.jsonl.gz", "")).empty());
  for (const fs::path& p : {plain, gz, gz_unnamed}) fs::remove(p);
}

TEST(RecordLines, ATornLastLineIsDroppedAndRepairedOnlyIfAsked) {
  const std::string whole = three_records();
  const std::string torn = whole + record("c/s3/e0/x", 4).dump().substr(0, 12);
  const fs::path p = write_plain("torn.jsonl", torn);
  EXPECT_EQ(read_record_lines(p).size(), 3u);
  EXPECT_EQ(fs::file_size(p), torn.size());  // not asked: untouched
  RecordLinesOptions repair;
  repair.repair = true;
  EXPECT_EQ(read_record_lines(p, repair).size(), 3u);
  EXPECT_EQ(fs::file_size(p), whole.size());  // cut back to the last complete line
  EXPECT_EQ(read_record_lines(p, repair).size(), 3u);
  EXPECT_EQ(fs::file_size(p), whole.size());  // a whole file is left as it is
  // A last line that is whole JSON but has no newline is torn too.
  const fs::path q = write_plain("torn_json.jsonl", whole + record("c/s3/e0/x", 4).dump());
  EXPECT_EQ(read_record_lines(q, repair).size(), 3u);
  EXPECT_EQ(fs::file_size(q), whole.size());
  // A gzip file is never written.
  const fs::path gz = write_gzip("torn.jsonl.gz", torn);
  const auto gz_size = fs::file_size(gz);
  EXPECT_EQ(read_record_lines(gz, repair).size(), 3u);
  EXPECT_EQ(fs::file_size(gz), gz_size);
  for (const fs::path& f : {p, q, gz}) fs::remove(f);
}

TEST(RecordLines, ErrorsNameTheFileAndLine) {
  const std::string good = record("a/s1/e0/x", 1).dump() + "\n";
  const fs::path bad = write_plain("bad.jsonl", good + "\n" + "{\"key\":\"a/s1/e0/y\",\"value\":\n" + good);
  EXPECT_EQ(error_of([&] { read_record_lines(bad); }).rfind(bad.string() + ":3: malformed record: ", 0), 0u)
      << error_of([&] { read_record_lines(bad); });
  const fs::path gz = write_gzip("bad.jsonl.gz", good + "[1,2]\n");
  EXPECT_EQ(error_of([&] { read_record_lines(gz); }), gz.string() + ":2: not a JSON object, got array");
  const fs::path missing = temp_path("missing.jsonl");
  EXPECT_EQ(error_of([&] { read_record_lines(missing); }), "cannot read '" + missing.string() + "': no such file");
  RecordLinesOptions empty;
  empty.missing = MissingRecordFile::kEmpty;
  EXPECT_TRUE(read_record_lines(missing, empty).empty());
  EXPECT_FALSE(fs::exists(missing));
  // A gzip file cut short is an error, not a quietly shorter run.
  const std::string packed = [&] {
    const fs::path full = write_gzip("full.jsonl.gz", three_records());
    std::ifstream in(full, std::ios::binary);
    std::string s{std::istreambuf_iterator<char>(in), {}};
    fs::remove(full);
    return s;
  }();
  const fs::path cut = write_plain("cut.jsonl.gz", packed.substr(0, packed.size() / 2));
  EXPECT_NE(error_of([&] { read_record_lines(cut); }).find("cannot decompress '" + cut.string() + "'"),
            std::string::npos)
      << error_of([&] { read_record_lines(cut); });
  // An exception of the callback passes through unchanged.
  EXPECT_THROW(for_each_record_line(gz, {}, [](json&&, std::size_t) { throw std::out_of_range("stop"); }),
               std::out_of_range);
  for (const fs::path& f : {bad, gz, cut}) fs::remove(f);
}

TEST(RecordLines, TheKeyFilterParsesOnlyTheWantedLines) {
  const std::string text = record("a/s1/e0/x", 1).dump() + "\n" +
                           "{\"key\":\"a/s1/e0/y\",\"value\": this line is no JSON but is not wanted\n" +
                           record("b/s2/e1/x", 3, 100000).dump() + "\n" + record("a/s1/e0/x", 99).dump() + "\n" +
                           "\n" + record("c/s3/e0/x", 4).dump() + "\n";
  for (const bool gzip : {false, true}) {
    SCOPED_TRACE(gzip ? "gzip" : "plain");
    const fs::path p = gzip ? write_gzip("keys.jsonl.gz", text) : write_plain("keys.jsonl", text);
    RecordLinesOptions o;
    o.keys = std::set<std::string>{"a/s1/e0/x", "b/s2/e1/x", "not/a/key"};
    std::map<std::string, std::pair<json, std::size_t>> got;
    for_each_record_line(p, o, [&](json&& r, std::size_t line) {
      EXPECT_TRUE(got.emplace(r.at("key").get<std::string>(), std::make_pair(r, line)).second);
    });
    ASSERT_EQ(got.size(), 2u);  // exactly the wanted keys that have a record
    EXPECT_EQ(got.at("a/s1/e0/x").first, record("a/s1/e0/x", 1));  // the first record of a key counts
    EXPECT_EQ(got.at("a/s1/e0/x").second, 1u);
    EXPECT_EQ(got.at("b/s2/e1/x").first, record("b/s2/e1/x", 3, 100000));
    EXPECT_EQ(got.at("b/s2/e1/x").second, 3u);
    o.require_every_key = true;
    EXPECT_EQ(error_of([&] { read_record_lines(p, o); }), p.string() + ": no record of 'not/a/key'");
    o.keys = std::set<std::string>{"a/s1/e0/y"};  // wanted: now its line is parsed
    EXPECT_EQ(error_of([&] { read_record_lines(p, o); }).rfind(p.string() + ":2: malformed record: ", 0), 0u);
    fs::remove(p);
  }
  const fs::path no_key = write_plain("no_key.jsonl", record("a/s1/e0/x", 1).dump() + "\n{\"value\":2}\n");
  RecordLinesOptions o;
  o.keys = std::set<std::string>{"a/s1/e0/x"};
  EXPECT_EQ(error_of([&] { read_record_lines(no_key, o); }).rfind(no_key.string() + ":2: not an episode record", 0), 0u);
  EXPECT_EQ(read_record_lines(no_key).size(), 2u);  // without a filter a key is not required
  o.missing = MissingRecordFile::kEmpty;
  o.require_every_key = true;
  const fs::path missing = temp_path("missing_keys.jsonl");
  EXPECT_EQ(error_of([&] { read_record_lines(missing, o); }), missing.string() + ": no record of 'a/s1/e0/x'");
  fs::remove(no_key);
}

// The committed paper records: the filtered stream gives, for keys from the
// start, middle and end of the file, exactly the JSON of an independent
// whole-file parse (gunzip all, split at '\n', parse every line), as the
// reader it replaced (replay's) did; and the whole file reads the same
// plain and gzipped.
TEST(RecordLines, ThePaperRecordsReadAsAWholeFileParseReadsThem) {
  const fs::path gz = fs::path(RAPPIDS_TEST_SOURCE_DIR) / "results/paper/episodes.jsonl.gz";
  if (!fs::exists(gz)) GTEST_SKIP() << gz << " is not committed";
  const std::string text = gunzip_file(gz);
  std::vector<std::string> lines;
  std::vector<json> oracle;
  for (std::size_t begin = 0, end; (end = text.find('\n', begin)) != std::string::npos; begin = end + 1) {
    lines.push_back(text.substr(begin, end - begin));
    oracle.push_back(json::parse(lines.back()));
  }
  ASSERT_GT(oracle.size(), 100u);
  std::set<std::string> wanted;
  for (const std::size_t i : {std::size_t{0}, std::size_t{1}, oracle.size() / 3, oracle.size() / 2, oracle.size() - 1})
    wanted.insert(oracle[i].at("key").get<std::string>());
  RecordLinesOptions o;
  o.keys = wanted;
  o.require_every_key = true;
  std::map<std::string, json> got;
  for_each_record_line(gz, o, [&](json&& r, std::size_t line) {
    EXPECT_EQ(r, oracle.at(line - 1));
    EXPECT_EQ(r.dump(), lines.at(line - 1));  // the record's own bytes
    got.emplace(r.at("key").get<std::string>(), std::move(r));
  });
  EXPECT_EQ(got.size(), wanted.size());
  const fs::path plain = write_plain("paper.jsonl", text);
  const auto all = read_record_lines(plain);
  EXPECT_EQ(all, oracle);
  EXPECT_EQ(read_record_lines(gz), oracle);
  fs::remove(plain);
}

TEST(RecordLines, TheTextReaderGivesEachLinesBytesAndKeyWithoutAParse) {
  // A line that is not JSON at all still comes through: nothing is parsed.
  const std::string text = "{\"a\":1,\"key\":\"k1\"}\n\n  \nnot json\n{\"key\":\"k2\",\"v\":\"x\\\"y\"}\n{\"torn";
  for (const fs::path& p : {write_plain("text.jsonl", text), write_gzip("text.jsonl.gz", text)}) {
    std::vector<std::string> texts, keys;
    std::vector<std::size_t> numbers;
    for_each_record_text(p, {}, [&](std::string_view t, std::string_view k, std::size_t n) {
      texts.emplace_back(t);
      keys.emplace_back(k);
      numbers.push_back(n);
    });
    EXPECT_EQ(texts, (std::vector<std::string>{"{\"a\":1,\"key\":\"k1\"}", "not json", "{\"key\":\"k2\",\"v\":\"x\\\"y\"}"}));
    EXPECT_EQ(keys, (std::vector<std::string>{"k1", "", "k2"}));
    EXPECT_EQ(numbers, (std::vector<std::size_t>{1, 4, 5}));
    fs::remove(p);
  }
  RecordLinesOptions filtered;
  filtered.keys = std::set<std::string>{"k1"};
  EXPECT_THROW(for_each_record_text(temp_path("none"), filtered, [](std::string_view, std::string_view, std::size_t) {}),
               std::invalid_argument);
  RecordLinesOptions missing_ok;
  missing_ok.missing = MissingRecordFile::kEmpty;
  std::size_t calls = 0;
  for_each_record_text(temp_path("none"), missing_ok, [&](std::string_view, std::string_view, std::size_t) { ++calls; });
  EXPECT_EQ(calls, 0u);
}

}  // namespace
}  // namespace rappids
