// Binary VTK XML documents (.vtp, .vti: appended raw data, zlib blocks with
// UInt64 headers) decoded as VTK's reader decodes them, for the tests that
// read what the writer (src/shakedem/io/vtk.cpp) wrote.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "figure_test_support.hpp"

namespace vtk_test {

// A .vtp document split as VTK's reader reads it: the markup (up to the
// appended section) and the appended bytes (after the '_').
struct Vtp {
  std::string markup, appended;
  std::string tail;  // what follows the appended bytes
};
inline Vtp split_vtp(const std::string& doc) {
  Vtp v;
  const std::size_t at = doc.find("<AppendedData encoding=\"raw\">");
  if (at == std::string::npos) return v;
  v.markup = doc.substr(0, at) + "</VTKFile>\n";
  const std::size_t us = doc.find('_', at);
  const std::size_t end = doc.rfind("\n  </AppendedData>");
  if (us == std::string::npos || end == std::string::npos || end < us) return v;
  v.appended = doc.substr(us + 1, end - us - 1);
  v.tail = doc.substr(end);
  return v;
}

inline std::uint64_t u64_at(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  if (at + 8 <= s.size()) std::memcpy(&v, s.data() + at, 8);
  return v;
}

// The bytes of an appended array at `offset`: VTK's zlib block format with
// UInt64 headers (blocks, block size, last partial block size, compressed sizes).
inline std::string inflate_array(const std::string& appended, std::size_t offset, std::uint64_t* blocks_out = nullptr) {
  const std::uint64_t blocks = u64_at(appended, offset), block = u64_at(appended, offset + 8),
                      last = u64_at(appended, offset + 16);
  if (blocks_out) *blocks_out = blocks;
  std::size_t at = offset + 24 + 8 * blocks;
  std::string out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    const std::uint64_t csize = u64_at(appended, offset + 24 + 8 * b);
    const std::uint64_t size = b + 1 == blocks && last != 0 ? last : block;
    std::string chunk(size, '\0');
    uLongf len = static_cast<uLongf>(size);
    if (at + csize > appended.size() ||
        uncompress(reinterpret_cast<Bytef*>(chunk.data()), &len, reinterpret_cast<const Bytef*>(appended.data() + at),
                   static_cast<uLong>(csize)) != Z_OK ||
        len != size)
      return "<bad block>";
    out += chunk;
    at += csize;
  }
  return out;
}

// The values of the DataArray called `name` (its type from the markup).
inline std::vector<double> data_array(const std::string& doc, const std::string& name) {
  const Vtp v = split_vtp(doc);
  const std::size_t at = v.markup.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const std::size_t open = v.markup.rfind('<', at), close = v.markup.find('>', at);
  const std::string tag = v.markup.substr(open, close - open + 1);
  const std::string type = figure_test::attribute(tag, "type");
  const std::string bytes = inflate_array(v.appended, std::stoull(figure_test::attribute(tag, "offset")));
  std::vector<double> out;
  const auto read = [&](auto zero) {
    using T = decltype(zero);
    for (std::size_t k = 0; k + sizeof(T) <= bytes.size(); k += sizeof(T)) {
      T x;
      std::memcpy(&x, bytes.data() + k, sizeof(T));
      out.push_back(static_cast<double>(x));
    }
  };
  if (type == "Float32") read(float{});
  else if (type == "Float64") read(double{});
  else if (type == "Int32") read(std::int32_t{});
  else if (type == "UInt8") read(std::uint8_t{});
  return out;
}

}  // namespace vtk_test
