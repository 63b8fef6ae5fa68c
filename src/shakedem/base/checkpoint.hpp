// Checkpoint files: named records of exact binary values, to continue a run
// bit for bit (docs/checkpoint.md has the layout and the records each
// experiment writes).
//
// Layout, all integers little-endian (a big-endian host refuses to read or write):
//   "SHAKEDEM-CHECKPOINT\n"            20 bytes, the magic
//   u32 format version                 kCheckpointFormat
//   u64 record count
//   per record: u32 name length, name bytes, u8 kind (1 f64, 2 i64, 3 text),
//               u64 element count, the elements (8 bytes each; text: 1)
//   u32 CRC-32 (zlib's) of every byte before it
// Doubles are stored as their 8 bytes, so a value read back is the value
// written, NaN payloads and signed zeros included.
//
// A reader checks the magic, the version, the size of every record against
// the file's length and the checksum before handing out any value, and every
// get names the record it wanted: a damaged or foreign file is a
// ParameterError naming the file and what is wrong, never a crash.
#pragma once

#include <fmt/format.h>
#include <zlib.h>

#include <bit>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "shakedem/base/atomic_file.hpp"
#include "shakedem/base/error.hpp"

namespace shakedem {

inline constexpr std::string_view kCheckpointMagic = "SHAKEDEM-CHECKPOINT\n";
inline constexpr std::uint32_t kCheckpointFormat = 1;
// The largest checkpoint read back [bytes] (a bed of 10^7 spheres is ~4 GB).
inline constexpr std::uint64_t kCheckpointMaxBytes = std::uint64_t{16} << 30;

static_assert(std::endian::native == std::endian::little, "checkpoint files are little-endian");

enum class RecordKind : std::uint8_t { f64 = 1, i64 = 2, text = 3 };

inline std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  // zlib's crc32 takes a uInt length: feed it in pieces of at most 1 GiB.
  while (!bytes.empty()) {
    const std::size_t k = std::min<std::size_t>(bytes.size(), std::size_t{1} << 30);
    crc = static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(k)));
    bytes.remove_prefix(k);
  }
  return crc;
}

class CheckpointWriter {
 public:
  void put(std::string_view name, const std::vector<double>& v) { record(name, RecordKind::f64, v.data(), v.size()); }
  void put(std::string_view name, double x) { record(name, RecordKind::f64, &x, 1); }
  void put_int(std::string_view name, const std::vector<std::int64_t>& v) {
    record(name, RecordKind::i64, v.data(), v.size());
  }
  void put_int(std::string_view name, std::int64_t x) { record(name, RecordKind::i64, &x, 1); }
  void put_text(std::string_view name, std::string_view s) { record(name, RecordKind::text, s.data(), s.size()); }

  // The whole file as bytes (header, records, checksum).
  std::string bytes() const {
    std::string out(kCheckpointMagic);
    append(out, kCheckpointFormat);
    append(out, static_cast<std::uint64_t>(count_));
    out += body_;
    append(out, crc32_of(out));
    return out;
  }
  // Written atomically (temporary file, sync, rename).
  void save(const std::filesystem::path& path) const { write_file_atomically(path, bytes()); }

 private:
  template <class T>
  static void append(std::string& out, T x) {
    char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    out.append(b, sizeof(T));
  }
  void record(std::string_view name, RecordKind kind, const void* data, std::size_t count) {
    append(body_, static_cast<std::uint32_t>(name.size()));
    body_.append(name);
    append(body_, static_cast<std::uint8_t>(kind));
    append(body_, static_cast<std::uint64_t>(count));
    body_.append(static_cast<const char*>(data), count * (kind == RecordKind::text ? 1 : 8));
    ++count_;
  }
  std::string body_;
  std::size_t count_ = 0;
};

class CheckpointReader {
 public:
  // Parses `bytes`; `origin` names the file in messages.
  CheckpointReader(std::string bytes, std::string origin) : bytes_(std::move(bytes)), origin_(std::move(origin)) {
    parse();
  }
  static CheckpointReader load(const std::filesystem::path& path) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw ParameterError(fmt::format("checkpoint {}: cannot read it ({})", path.string(), ec.message()));
    if (size > kCheckpointMaxBytes)
      throw ParameterError(fmt::format("checkpoint {}: {} bytes, more than the {} bytes a checkpoint may have",
                                       path.string(), size, kCheckpointMaxBytes));
    std::ifstream in(path, std::ios::binary);
    std::string bytes(size, '\0');
    if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(size)))
      throw ParameterError(fmt::format("checkpoint {}: cannot read it", path.string()));
    return CheckpointReader(std::move(bytes), path.string());
  }

  bool has(std::string_view name) const { return index_.find(std::string(name)) != index_.end(); }
  // The record `name` of `expected` elements (SIZE_MAX: any count).
  std::vector<double> f64s(std::string_view name, std::size_t expected = SIZE_MAX) const {
    const Entry& e = find(name, RecordKind::f64, expected);
    std::vector<double> v(e.count);
    if (e.count > 0) std::memcpy(v.data(), bytes_.data() + e.offset, e.count * 8);
    return v;
  }
  double f64(std::string_view name) const { return f64s(name, 1)[0]; }
  std::vector<std::int64_t> i64s(std::string_view name, std::size_t expected = SIZE_MAX) const {
    const Entry& e = find(name, RecordKind::i64, expected);
    std::vector<std::int64_t> v(e.count);
    if (e.count > 0) std::memcpy(v.data(), bytes_.data() + e.offset, e.count * 8);
    return v;
  }
  std::int64_t i64(std::string_view name) const { return i64s(name, 1)[0]; }
  std::string text(std::string_view name) const {
    const Entry& e = find(name, RecordKind::text, SIZE_MAX);
    return bytes_.substr(e.offset, e.count);
  }
  const std::string& origin() const { return origin_; }
  [[noreturn]] void fail(std::string_view what) const {
    throw ParameterError(fmt::format("checkpoint {}: {}", origin_, what));
  }

 private:
  struct Entry {
    RecordKind kind;
    std::size_t count, offset;
  };
  const Entry& find(std::string_view name, RecordKind kind, std::size_t expected) const {
    const auto it = index_.find(std::string(name));
    if (it == index_.end()) fail(fmt::format("no record {} (written by another experiment or version?)", name));
    const Entry& e = it->second;
    if (e.kind != kind) fail(fmt::format("record {} has the wrong kind", name));
    if (expected != SIZE_MAX && e.count != expected)
      fail(fmt::format("record {} has {} values, this run needs {} (another scenario?)", name, e.count, expected));
    return e;
  }
  template <class T>
  T take(std::size_t& at, std::string_view what) const {
    if (at > end_ || end_ - at < sizeof(T)) fail(fmt::format("cut short in {}", what));
    T x;
    std::memcpy(&x, bytes_.data() + at, sizeof(T));
    at += sizeof(T);
    return x;
  }
  void parse() {
    if (bytes_.size() < kCheckpointMagic.size() + 16 || bytes_.compare(0, kCheckpointMagic.size(), kCheckpointMagic))
      fail("not a shakedem checkpoint");
    const std::size_t body_end = bytes_.size() - 4;
    end_ = body_end;  // every read stays before the checksum: at <= body_end throughout
    std::uint32_t stored;
    std::memcpy(&stored, bytes_.data() + body_end, 4);
    std::size_t at = kCheckpointMagic.size();
    const auto format = take<std::uint32_t>(at, "the header");
    if (format != kCheckpointFormat)
      fail(fmt::format("format {}, this shakedem reads format {}", format, kCheckpointFormat));
    if (crc32_of(std::string_view(bytes_).substr(0, body_end)) != stored)
      fail("the checksum does not match (the file is damaged or cut short)");
    const auto count = take<std::uint64_t>(at, "the header");
    for (std::uint64_t r = 0; r < count; ++r) {
      const auto len = take<std::uint32_t>(at, "a record's name");
      if (body_end - at < len) fail("cut short in a record's name");
      std::string name = bytes_.substr(at, len);
      at += len;
      const auto kind = take<std::uint8_t>(at, name);
      if (kind < 1 || kind > 3) fail(fmt::format("record {} has an unknown kind {}", name, kind));
      const auto n = take<std::uint64_t>(at, name);
      const std::uint64_t width = kind == 3 ? 1 : 8;
      if (n > (body_end - at) / width) fail(fmt::format("record {} runs past the end of the file", name));
      index_[name] = {static_cast<RecordKind>(kind), static_cast<std::size_t>(n), at};
      at += static_cast<std::size_t>(n * width);
    }
    if (at != body_end) fail("bytes after the last record");
  }
  std::string bytes_, origin_;
  std::size_t end_ = 0;  // the records end here (the checksum follows)
  std::map<std::string, Entry, std::less<>> index_;
};

}  // namespace shakedem
