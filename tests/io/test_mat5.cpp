// MATLAB 5 MAT-file reader: hand-built files (both byte orders, compressed and not, small
// elements, integer storage of doubles, complex, unsupported classes), every kind of bad input,
// and gatk_2d/refresults.mat, whose rates must be the time derivative of its own angles.
#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "gaitid/io/mat5.hpp"
#include "test_helpers.hpp"

using namespace gaitid::io;

namespace {

/// A minimal MAT5 writer for the tests (independent of the reader's code paths).
struct MatWriter {
  bool big = false;
  std::vector<std::uint8_t> out;

  void u16(std::vector<std::uint8_t>& b, std::uint16_t v) const {
    if (big) b.push_back(v >> 8), b.push_back(v & 0xff);
    else b.push_back(v & 0xff), b.push_back(v >> 8);
  }
  void u32(std::vector<std::uint8_t>& b, std::uint32_t v) const {
    for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(big ? v >> (24 - 8 * i) : v >> (8 * i)));
  }
  void f64(std::vector<std::uint8_t>& b, double d) const {
    std::uint64_t u;
    std::memcpy(&u, &d, 8);
    for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(big ? u >> (56 - 8 * i) : u >> (8 * i)));
  }
  void pad(std::vector<std::uint8_t>& b) const {
    while (b.size() % 8) b.push_back(0);
  }
  /// Tag + payload (+ padding); small format when it fits in 4 bytes and `small` is set.
  void element(std::vector<std::uint8_t>& b, std::uint32_t type, const std::vector<std::uint8_t>& payload,
               bool small = false) const {
    if (small && payload.size() <= 4) {
      u32(b, static_cast<std::uint32_t>(payload.size() << 16) | type);
      std::vector<std::uint8_t> p = payload;
      p.resize(4, 0);
      b.insert(b.end(), p.begin(), p.end());
      return;
    }
    u32(b, type);
    u32(b, static_cast<std::uint32_t>(payload.size()));
    b.insert(b.end(), payload.begin(), payload.end());
    pad(b);
  }
  std::vector<std::uint8_t> header() const {
    std::vector<std::uint8_t> h(128, ' ');
    const std::string text = "MATLAB 5.0 MAT-file, written by the gaitid tests";
    std::memcpy(h.data(), text.data(), text.size());
    for (int i = 116; i < 124; ++i) h[i] = 0;
    std::vector<std::uint8_t> v;
    u16(v, 0x0100);
    h[124] = v[0], h[125] = v[1];
    if (big) h[126] = 'M', h[127] = 'I';
    else h[126] = 'I', h[127] = 'M';
    return h;
  }
  /// A miMATRIX of class `cls` with the real part stored as `data_type` (values as given).
  std::vector<std::uint8_t> matrix(const std::string& name, int cls, std::vector<int> dims,
                                   const std::vector<double>& re, std::uint32_t data_type = 9,
                                   const std::vector<double>* im = nullptr, bool small_name = true) const {
    std::vector<std::uint8_t> body, p;
    u32(p, static_cast<std::uint32_t>(cls) | (im ? 0x0800u : 0u));
    u32(p, 0);
    element(body, 6, p);
    p.clear();
    for (int d : dims) u32(p, static_cast<std::uint32_t>(d));
    element(body, 5, p);
    element(body, 1, std::vector<std::uint8_t>(name.begin(), name.end()), small_name);
    auto part = [&](const std::vector<double>& v) {
      std::vector<std::uint8_t> q;
      for (double x : v) {
        if (data_type == 9) f64(q, x);
        else if (data_type == 2) q.push_back(static_cast<std::uint8_t>(x));
        else if (data_type == 3) u16(q, static_cast<std::uint16_t>(static_cast<std::int16_t>(x)));
        else if (data_type == 5) u32(q, static_cast<std::uint32_t>(static_cast<std::int32_t>(x)));
      }
      element(body, data_type, q);
    };
    if (cls >= 6) {
      part(re);
      if (im) part(*im);
    }
    std::vector<std::uint8_t> m;
    element(m, 14, body);
    return m;
  }
  std::vector<std::uint8_t> compressed(const std::vector<std::uint8_t>& element_bytes) const {
    uLongf n = compressBound(static_cast<uLong>(element_bytes.size()));
    std::vector<std::uint8_t> z(n);
    EXPECT_EQ(compress(z.data(), &n, element_bytes.data(), static_cast<uLong>(element_bytes.size())), Z_OK);
    z.resize(n);
    std::vector<std::uint8_t> e;
    u32(e, 15);
    u32(e, static_cast<std::uint32_t>(z.size()));
    e.insert(e.end(), z.begin(), z.end());  // no padding after a compressed element
    return e;
  }
};

std::vector<std::uint8_t> cat(std::vector<std::vector<std::uint8_t>> parts) {
  std::vector<std::uint8_t> o;
  for (auto& p : parts) o.insert(o.end(), p.begin(), p.end());
  return o;
}

Mat5File parse(const std::vector<std::uint8_t>& b, const std::string& name = "test.mat") {
  return parse_mat5(b.data(), b.size(), name);
}

}  // namespace

TEST(Mat5, HandBuiltFileBothByteOrdersCompressedAndNot) {
  const std::vector<double> a = {1.5, -2.25, 3.0, 1e-300, -0.0, 6.02214076e23};  // 2 x 3, column-major
  for (bool big : {false, true}) {
    MatWriter w;
    w.big = big;
    const auto file = cat({w.header(), w.matrix("A", 6, {2, 3}, a), w.compressed(w.matrix("B", 6, {3, 1}, {7, 8, 9})),
                           w.matrix("ints", 6, {1, 4}, {0, 255, 17, 3}, 2),  // doubles stored as miUINT8
                           w.matrix("neg", 6, {1, 2}, {-32768, 1234}, 3),     // as miINT16
                           w.matrix("big32", 12, {1, 1}, {-123456789}, 5),    // int32 class
                           w.matrix("s", 2, {1, 1}, {})});                    // a struct: skipped
    const Mat5File f = parse(file);
    EXPECT_EQ(f.big_endian, big);
    EXPECT_EQ(f.header_text, "MATLAB 5.0 MAT-file, written by the gaitid tests");
    const MatArray& A = f.get("A");
    ASSERT_EQ(A.rows(), 2u);
    ASSERT_EQ(A.cols(), 3u);
    EXPECT_EQ(A.at(0, 0), 1.5);
    EXPECT_EQ(A.at(1, 0), -2.25);
    EXPECT_EQ(A.at(0, 1), 3.0);
    EXPECT_EQ(A.at(1, 1), 1e-300);
    EXPECT_EQ(A.at(1, 2), 6.02214076e23);
    EXPECT_TRUE(std::signbit(A.at(0, 2)));
    EXPECT_EQ(f.get("B").column(0), (std::vector<double>{7, 8, 9}));
    EXPECT_EQ(f.get("ints").real, (std::vector<double>{0, 255, 17, 3}));
    EXPECT_EQ(f.get("neg").real, (std::vector<double>{-32768, 1234}));
    EXPECT_EQ(f.get("big32").at(0, 0), -123456789.0);
    EXPECT_EQ(f.get("big32").mx_class, 12);
    ASSERT_EQ(f.skipped.size(), 1u);
    EXPECT_EQ(f.skipped[0].class_name, "struct");
    EXPECT_READ_ERROR(f.get("s"), "test.mat", "'s'", "unsupported type struct");
    EXPECT_READ_ERROR(f.get("C"), "test.mat", "'C'", "A", "B", "s (struct)");
  }
}

TEST(Mat5, ComplexAndNDimensionalAndLongName) {
  MatWriter w;
  const std::vector<double> re = {1, 2, 3, 4, 5, 6, 7, 8}, im = {-1, -2, -3, -4, -5, -6, -7, -8};
  const auto file = cat({w.header(), w.compressed(w.matrix("a_rather_long_name", 6, {2, 2, 2}, re, 9, &im, false))});
  const Mat5File f = parse(file);
  const MatArray& a = f.get("a_rather_long_name");
  EXPECT_TRUE(a.complex);
  EXPECT_EQ(a.dims, (std::vector<std::size_t>{2, 2, 2}));
  EXPECT_EQ(a.cols(), 4u);
  EXPECT_EQ(a.real, re);
  EXPECT_EQ(a.imag, im);
}

TEST(Mat5, BadInputNamesFileAndProblem) {
  MatWriter w;
  const auto good = cat({w.header(), w.matrix("A", 6, {2, 3}, {1, 2, 3, 4, 5, 6})});
  EXPECT_READ_ERROR(parse(std::vector<std::uint8_t>(good.begin(), good.begin() + 60), "short.mat"), "short.mat",
                    "128-byte", "truncated");
  {
    std::vector<std::uint8_t> text(200, 'x');
    EXPECT_READ_ERROR(parse(text, "notes.txt"), "notes.txt", "not a MAT5 file");
  }
  {
    auto b = good;
    b[124] = 0, b[125] = 2;
    EXPECT_READ_ERROR(parse(b, "v.mat"), "v.mat", "byte offset 124", "version");
  }
  // Cut inside the matrix element.
  EXPECT_READ_ERROR(parse(std::vector<std::uint8_t>(good.begin(), good.end() - 20), "cut.mat"), "cut.mat", "truncated");
  // A header claiming more dimensions product than data present.
  {
    auto bad = cat({w.header(), w.matrix("A", 6, {3, 3}, {1, 2, 3, 4, 5, 6})});
    EXPECT_READ_ERROR(parse(bad, "dims.mat"), "dims.mat", "9 values", "'A'");
  }
  // Unsupported data type for the real part (miUTF16 = 17).
  {
    auto b = good;
    // real-part tag sits after flags (16), dims (16) and the small name element (8) in the matrix body.
    const std::size_t tag = 128 + 8 + 16 + 16 + 8;
    ASSERT_EQ(b[tag], 9);
    b[tag] = 17;
    EXPECT_READ_ERROR(parse(b, "utf.mat"), "utf.mat", "unsupported type miUTF16");
  }
  // A top-level element that is neither a matrix nor compressed.
  {
    std::vector<std::uint8_t> e;
    w.element(e, 9, std::vector<std::uint8_t>(8, 0));
    EXPECT_READ_ERROR(parse(cat({w.header(), e}), "top.mat"), "top.mat", "miMATRIX (14) or miCOMPRESSED (15)", "miDOUBLE");
  }
  // Compressed element: corrupt stream, truncated stream.
  {
    auto z = w.compressed(w.matrix("B", 6, {50, 1}, std::vector<double>(50, 1.25)));
    auto corrupt = z;
    for (std::size_t i = 10; i < corrupt.size(); i += 3) corrupt[i] ^= 0x5a;
    EXPECT_READ_ERROR(parse(cat({w.header(), corrupt}), "z.mat"), "z.mat", "byte offset 128");
    auto cut = z;
    cut.resize(z.size() - 6);
    const std::uint32_t n = static_cast<std::uint32_t>(cut.size() - 8);
    std::memcpy(&cut[4], &n, 4);
    EXPECT_READ_ERROR(parse(cat({w.header(), cut}), "zcut.mat"), "zcut.mat", "truncated");
  }
  // Missing file.
  EXPECT_READ_ERROR(read_mat5("/nonexistent/dir/x.mat"), "/nonexistent/dir/x.mat", "cannot open");
}

TEST(Mat5, InflateLimitIsAnError) {
  MatWriter w;
  const auto file = cat({w.header(), w.compressed(w.matrix("Z", 6, {1000, 1}, std::vector<double>(1000, 0.0)))});
  Mat5Options opt;
  opt.max_inflated_bytes = 1000;
  EXPECT_READ_ERROR(parse_mat5(file.data(), file.size(), "bomb.mat", opt), "bomb.mat", "at most 1000 bytes");
}

TEST(Mat5, Gatk2dRefresultsRatesAreDerivativesOfItsAngles) {
  GAITID_REQUIRE_DATA(path, "gatk_2d/refresults.mat");
  const Mat5File f = read_mat5(path);
  const MatArray& r = f.get("refresults");
  ASSERT_EQ(r.rows(), 301u);
  ASSERT_EQ(r.cols(), 15u);
  EXPECT_EQ(r.mx_class, 6);
  // Columns 0-2 angles (rad), 3-5 their rates (rad/s), at 100 Hz: central differences of the
  // angles must match the stored rates (an independent check of order and decoding).
  for (int j = 0; j < 3; ++j) {
    double err = 0, scale = 0;
    int n = 0;
    for (std::size_t i = 20; i + 20 < r.rows(); ++i) {
      const double a0 = r.at(i - 1, j), a1 = r.at(i + 1, j), rate = r.at(i, 3 + j);
      if (!std::isfinite(a0) || !std::isfinite(a1) || !std::isfinite(rate)) continue;
      const double fd = (a1 - a0) / 0.02;
      err += (fd - rate) * (fd - rate);
      scale += rate * rate;
      ++n;
    }
    ASSERT_GT(n, 200);
    EXPECT_LT(std::sqrt(err / n), 0.05 * std::sqrt(scale / n)) << "joint " << j;
  }
  // Knee flexion positive, within anatomical range somewhere between 0 and 80 degrees.
  double kmin = 1e9, kmax = -1e9;
  for (std::size_t i = 0; i < r.rows(); ++i) kmin = std::min(kmin, r.at(i, 1)), kmax = std::max(kmax, r.at(i, 1));
  EXPECT_GT(kmax, 0.9);
  EXPECT_LT(kmax, 1.4);
  EXPECT_GT(kmin, -0.2);
}
