#include "gaitid/io/mat5.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace gaitid::io {

namespace {

// MAT-file data types (miXXX) and array classes (mxXXX_CLASS), from MathWorks' "MAT-File Format".
enum : std::uint32_t {
  miINT8 = 1, miUINT8 = 2, miINT16 = 3, miUINT16 = 4, miINT32 = 5, miUINT32 = 6, miSINGLE = 7,
  miDOUBLE = 9, miINT64 = 12, miUINT64 = 13, miMATRIX = 14, miCOMPRESSED = 15, miUTF8 = 16,
  miUTF16 = 17, miUTF32 = 18
};

std::size_t type_size(std::uint32_t type) {
  switch (type) {
    case miINT8: case miUINT8: return 1;
    case miINT16: case miUINT16: return 2;
    case miINT32: case miUINT32: case miSINGLE: return 4;
    case miDOUBLE: case miINT64: case miUINT64: return 8;
    default: return 0;
  }
}

std::string type_name(std::uint32_t type) {
  switch (type) {
    case miINT8: return "miINT8";
    case miUINT8: return "miUINT8";
    case miINT16: return "miINT16";
    case miUINT16: return "miUINT16";
    case miINT32: return "miINT32";
    case miUINT32: return "miUINT32";
    case miSINGLE: return "miSINGLE";
    case miDOUBLE: return "miDOUBLE";
    case miINT64: return "miINT64";
    case miUINT64: return "miUINT64";
    case miMATRIX: return "miMATRIX";
    case miCOMPRESSED: return "miCOMPRESSED";
    case miUTF8: return "miUTF8";
    case miUTF16: return "miUTF16";
    case miUTF32: return "miUTF32";
    default: return "data type " + std::to_string(type);
  }
}

/// A byte range being parsed: the file itself or an inflated miCOMPRESSED element.
struct Buffer {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  bool swap = false;
  std::string source;
  /// Non-empty inside a compressed element: " (inflated byte offset ... of the element at ...)".
  std::size_t compressed_at = std::numeric_limits<std::size_t>::max();

  std::string where(std::size_t pos) const {
    if (compressed_at == std::numeric_limits<std::size_t>::max()) return at_byte(pos);
    return "byte " + std::to_string(pos) + " of the decompressed element at " + at_byte(compressed_at);
  }
  [[noreturn]] void fail(std::size_t pos, const std::string& expected, const std::string& found) const {
    throw ReadError(source, where(pos), expected, found);
  }
  void need(std::size_t pos, std::size_t n, const std::string& what) const {
    if (pos > size || n > size - pos)
      fail(pos, what + " (" + std::to_string(n) + " bytes)",
           "only " + std::to_string(pos > size ? 0 : size - pos) + " bytes left: the file is truncated");
  }
  std::uint16_t u16(std::size_t pos) const {
    std::uint16_t v = static_cast<std::uint16_t>(data[pos] | (data[pos + 1] << 8));
    if (swap) v = static_cast<std::uint16_t>((v >> 8) | (v << 8));
    return v;
  }
  std::uint32_t u32(std::size_t pos) const {
    std::uint32_t v;
    std::memcpy(&v, data + pos, 4);
    if (swap) v = __builtin_bswap32(v);
    return v;
  }
  std::uint64_t u64(std::size_t pos) const {
    std::uint64_t v;
    std::memcpy(&v, data + pos, 8);
    if (swap) v = __builtin_bswap64(v);
    return v;
  }
  /// Value i of an array of `type` starting at pos, as double.
  double number(std::uint32_t type, std::size_t pos, std::size_t i) const {
    const std::size_t p = pos + i * type_size(type);
    switch (type) {
      case miINT8: return static_cast<std::int8_t>(data[p]);
      case miUINT8: return data[p];
      case miINT16: return static_cast<std::int16_t>(u16(p));
      case miUINT16: return u16(p);
      case miINT32: return static_cast<std::int32_t>(u32(p));
      case miUINT32: return u32(p);
      case miSINGLE: {
        const std::uint32_t u = u32(p);
        float f;
        std::memcpy(&f, &u, 4);
        return f;
      }
      case miDOUBLE: {
        const std::uint64_t u = u64(p);
        double d;
        std::memcpy(&d, &u, 8);
        return d;
      }
      case miINT64: return static_cast<double>(static_cast<std::int64_t>(u64(p)));
      case miUINT64: return static_cast<double>(u64(p));
      default: return 0.0;
    }
  }
};

/// One data element: its type, payload range and where the next element starts.
struct Element {
  std::uint32_t type = 0;
  std::size_t tag = 0;      ///< offset of the tag
  std::size_t payload = 0;  ///< offset of the data
  std::size_t bytes = 0;    ///< data bytes
  std::size_t next = 0;     ///< offset of the following element
};

Element read_element(const Buffer& b, std::size_t pos) {
  b.need(pos, 8, "an 8-byte data element tag");
  Element e;
  e.tag = pos;
  const std::uint32_t first = b.u32(pos);
  if ((first >> 16) != 0) {  // small data element: type and size share the first word
    e.type = first & 0xffffu;
    e.bytes = first >> 16;
    e.payload = pos + 4;
    e.next = pos + 8;
    if (e.bytes > 4) b.fail(pos, "a small data element of at most 4 bytes", std::to_string(e.bytes) + " bytes");
    return e;
  }
  e.type = first;
  e.bytes = b.u32(pos + 4);
  e.payload = pos + 8;
  b.need(e.payload, e.bytes, "the " + type_name(e.type) + " element's data");
  // Elements are padded to 8 bytes; a compressed element is followed directly by the next tag.
  std::size_t len = e.bytes;
  if (e.type != miCOMPRESSED) len = (len + 7) / 8 * 8;
  e.next = std::min(b.size, e.payload + len);
  return e;
}

std::vector<std::uint8_t> inflate_element(const Buffer& b, const Element& e, const Mat5Options& opt) {
  z_stream zs{};
  if (inflateInit(&zs) != Z_OK) b.fail(e.tag, "a zlib stream", "zlib could not be initialised");
  std::vector<std::uint8_t> out;
  zs.next_in = const_cast<Bytef*>(b.data + e.payload);
  zs.avail_in = static_cast<uInt>(e.bytes);
  int rc = Z_OK;
  std::size_t chunk = std::max<std::size_t>(4096, std::min<std::size_t>(e.bytes * 4, std::size_t(1) << 24));
  while (rc != Z_STREAM_END) {
    const std::size_t have = out.size();
    if (have >= opt.max_inflated_bytes) {
      inflateEnd(&zs);
      b.fail(e.tag, "a compressed element that inflates to at most " + std::to_string(opt.max_inflated_bytes) + " bytes",
             "more");
    }
    const std::size_t grow = std::min(chunk, opt.max_inflated_bytes - have);
    out.resize(have + grow);
    zs.next_out = out.data() + have;
    zs.avail_out = static_cast<uInt>(grow);
    rc = inflate(&zs, Z_NO_FLUSH);
    out.resize(have + grow - zs.avail_out);
    if (rc == Z_NEED_DICT || rc == Z_DATA_ERROR || rc == Z_MEM_ERROR) {
      const std::string msg = zs.msg ? zs.msg : "error " + std::to_string(rc);
      inflateEnd(&zs);
      b.fail(e.tag, "a valid zlib stream in the miCOMPRESSED element", "corrupt data (" + msg + ")");
    }
    if (rc == Z_BUF_ERROR || (rc == Z_OK && zs.avail_in == 0 && zs.avail_out != 0)) {
      inflateEnd(&zs);
      b.fail(e.tag, "a complete zlib stream of " + std::to_string(e.bytes) + " bytes",
             "a stream that ends early: the compressed element is truncated");
    }
    chunk *= 2;
  }
  inflateEnd(&zs);
  return out;
}

std::string read_name(const Buffer& b, const Element& e) {
  if (e.type != miINT8 && e.type != miUINT8 && e.type != miUTF8)
    b.fail(e.tag, "the array name as miINT8", type_name(e.type));
  std::string s(reinterpret_cast<const char*>(b.data + e.payload), e.bytes);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

void parse_matrix(const Buffer& b, const Element& m, Mat5File& out) {
  if (m.bytes == 0) return;  // an empty placeholder matrix (MATLAB writes these in cells)
  const Buffer sub{b.data, m.payload + m.bytes, b.swap, b.source, b.compressed_at};
  const Element flags = read_element(sub, m.payload);
  if (flags.type != miUINT32 || flags.bytes != 8)
    sub.fail(flags.tag, "array flags (miUINT32, 8 bytes)", type_name(flags.type) + ", " + std::to_string(flags.bytes) + " bytes");
  const std::uint32_t word = sub.u32(flags.payload);
  const int cls = static_cast<int>(word & 0xffu);
  const bool complex = (word & 0x0800u) != 0;
  const Element dims_e = read_element(sub, flags.next);
  if (dims_e.type != miINT32 || dims_e.bytes % 4 != 0 || dims_e.bytes < 8)
    sub.fail(dims_e.tag, "dimensions (miINT32, at least 2)", type_name(dims_e.type) + ", " + std::to_string(dims_e.bytes) + " bytes");
  std::vector<std::size_t> dims;
  std::size_t count = 1;
  for (std::size_t i = 0; i < dims_e.bytes / 4; ++i) {
    const auto d = static_cast<std::int32_t>(sub.u32(dims_e.payload + 4 * i));
    if (d < 0) sub.fail(dims_e.tag, "non-negative dimensions", std::to_string(d));
    dims.push_back(static_cast<std::size_t>(d));
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / static_cast<std::size_t>(d))
      sub.fail(dims_e.tag, "dimensions whose product fits in memory", "an overflowing product");
    count *= static_cast<std::size_t>(d);
  }
  const Element name_e = read_element(sub, dims_e.next);
  const std::string name = read_name(sub, name_e);
  if (cls < 6 || cls > 15) {
    out.skipped.push_back({name, cls, mat5_class_name(cls)});
    return;
  }
  MatArray a;
  a.name = name;
  a.mx_class = cls;
  a.complex = complex;
  a.dims = dims;
  auto read_part = [&](std::size_t pos, std::vector<double>& v, const char* part) -> std::size_t {
    const Element d = read_element(sub, pos);
    const std::size_t ts = type_size(d.type);
    if (ts == 0)
      sub.fail(d.tag, std::string("a numeric data type for the ") + part + " part of '" + name + "'",
               "unsupported type " + type_name(d.type));
    if (d.bytes % ts != 0 || d.bytes / ts != count)
      sub.fail(d.tag, std::to_string(count) + " values of " + type_name(d.type) + " for the " + part + " part of '" +
                          name + "'",
               std::to_string(d.bytes) + " bytes (" + std::to_string(d.bytes / ts) + " values)");
    v.resize(count);
    for (std::size_t i = 0; i < count; ++i) v[i] = sub.number(d.type, d.payload, i);
    return d.next;
  };
  const std::size_t after = read_part(name_e.next, a.real, "real");
  if (complex) read_part(after, a.imag, "imaginary");
  out.arrays.push_back(std::move(a));
}

void parse_elements(const Buffer& b, std::size_t pos, Mat5File& out, const Mat5Options& opt, bool top) {
  while (pos < b.size) {
    if (b.size - pos < 8) {
      bool zeros = true;
      for (std::size_t i = pos; i < b.size; ++i) zeros = zeros && b.data[i] == 0;
      if (zeros) return;  // trailing padding
    }
    const Element e = read_element(b, pos);
    if (e.type == miCOMPRESSED) {
      if (!top) b.fail(e.tag, "a miMATRIX inside a compressed element", "another miCOMPRESSED element");
      const std::vector<std::uint8_t> raw = inflate_element(b, e, opt);
      const Buffer inner{raw.data(), raw.size(), b.swap, b.source, e.tag};
      parse_elements(inner, 0, out, opt, false);
    } else if (e.type == miMATRIX) {
      parse_matrix(b, e, out);
    } else {
      b.fail(e.tag, "a miMATRIX (14) or miCOMPRESSED (15) element", type_name(e.type));
    }
    pos = e.next;
  }
}

}  // namespace

std::size_t MatArray::cols() const {
  if (dims.size() < 2) return dims.empty() ? 0 : 1;
  std::size_t c = 1;
  for (std::size_t i = 1; i < dims.size(); ++i) c *= dims[i];
  return c;
}

double MatArray::at(std::size_t r, std::size_t c) const {
  if (r >= rows() || c >= cols())
    throw std::out_of_range("MatArray '" + name + "': element (" + std::to_string(r) + ", " + std::to_string(c) +
                            ") outside " + std::to_string(rows()) + " x " + std::to_string(cols()));
  return real[c * rows() + r];
}

std::vector<double> MatArray::column(std::size_t c) const {
  if (c >= cols())
    throw std::out_of_range("MatArray '" + name + "': column " + std::to_string(c) + " outside " +
                            std::to_string(cols()) + " columns");
  return std::vector<double>(real.begin() + static_cast<std::ptrdiff_t>(c * rows()),
                             real.begin() + static_cast<std::ptrdiff_t>((c + 1) * rows()));
}

const MatArray* Mat5File::find(const std::string& name) const {
  for (const auto& a : arrays)
    if (a.name == name) return &a;
  return nullptr;
}

const MatArray& Mat5File::get(const std::string& name) const {
  if (const MatArray* a = find(name)) return *a;
  for (const auto& s : skipped)
    if (s.name == name)
      throw ReadError(source, "variable '" + name + "'", "a numeric array", "unsupported type " + s.class_name);
  std::string have;
  for (const auto& a : arrays) have += (have.empty() ? "" : ", ") + a.name;
  for (const auto& s : skipped) have += (have.empty() ? "" : ", ") + s.name + " (" + s.class_name + ")";
  throw ReadError(source, "variable '" + name + "'", "a variable of that name",
                  "none (the file has: " + (have.empty() ? std::string("no variables") : have) + ")");
}

std::string mat5_class_name(int c) {
  switch (c) {
    case 1: return "cell";
    case 2: return "struct";
    case 3: return "object";
    case 4: return "char";
    case 5: return "sparse";
    case 6: return "double";
    case 7: return "single";
    case 8: return "int8";
    case 9: return "uint8";
    case 10: return "int16";
    case 11: return "uint16";
    case 12: return "int32";
    case 13: return "uint32";
    case 14: return "int64";
    case 15: return "uint64";
    case 16: return "function";
    case 17: return "opaque";
    default: return "class " + std::to_string(c);
  }
}

Mat5File parse_mat5(const std::uint8_t* data, std::size_t size, const std::string& source,
                    const Mat5Options& options) {
  Mat5File f;
  f.source = source;
  if (size < 128)
    throw ReadError(source, at_byte(0), "a 128-byte MAT-file header",
                    std::to_string(size) + " bytes: the file is truncated or not a MAT-file");
  std::string text(reinterpret_cast<const char*>(data), 116);
  const std::string hdf5_magic("\x89HDF", 4);
  if (text.compare(0, 4, hdf5_magic) == 0 || text.find("MATLAB 7.3") == 0)
    throw ReadError(source, at_byte(0), "a MATLAB 5 MAT-file", "a MATLAB 7.3 (HDF5) file, which is not supported");
  const char e0 = static_cast<char>(data[126]), e1 = static_cast<char>(data[127]);
  if (!((e0 == 'I' && e1 == 'M') || (e0 == 'M' && e1 == 'I'))) {
    const bool printable = text.compare(0, 6, "MATLAB") == 0;
    throw ReadError(source, at_byte(126), "the endian indicator 'IM' or 'MI' of a MATLAB 5 MAT-file",
                    printable ? "other bytes" : "other bytes: not a MAT5 file");
  }
  f.big_endian = (e0 == 'M');
  const Buffer b{data, size, f.big_endian, source, std::numeric_limits<std::size_t>::max()};
  const std::uint16_t version = b.u16(124);
  if (version != 0x0100) b.fail(124, "MAT-file version 0x0100", "version " + std::to_string(version));
  while (!text.empty() && (text.back() == ' ' || text.back() == '\0')) text.pop_back();
  f.header_text = text;
  parse_elements(b, 128, f, options, true);
  return f;
}

Mat5File read_mat5(const std::string& path, const Mat5Options& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReadError(path, "cannot open the file for reading");
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ReadError(path, "read error");
  return parse_mat5(bytes.data(), bytes.size(), path, options);
}

}  // namespace gaitid::io
