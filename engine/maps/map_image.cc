#include "engine/maps/map_image.h"

#include <climits>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "engine/common/printable.h"
#include "engine/common/read_file.h"
#include "engine/maps/map_server.h"

namespace evacsim::engine {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(const fs::path& file, const std::string& problem) {
  throw MapError(file.string() + ": " + problem);
}

bool IsSpace(char ch) {
  return ch == ' ' || ch == '\t' || ch == '\n' || ch == '\r' || ch == '\v' || ch == '\f';
}

// OpenCV's own limits too (CV_IO_MAX_IMAGE_PIXELS, CV_IO_MAX_IMAGE_WIDTH).
void CheckSize(const fs::path& file, std::uint64_t width, std::uint64_t height) {
  if (width * height > kMaxMapImagePixels || width > kMaxMapImageSide ||
      height > kMaxMapImageSide) {
    Fail(file, "image too large: " + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels (at most " + std::to_string(kMaxMapImagePixels) + ", and " +
                   std::to_string(kMaxMapImageSide) + " a side)");
  }
}

// ---------------------------------------------------------------- PGM header

struct PgmHeader {
  bool binary = false;
  int width = 0;
  int height = 0;
  int maxval = 0;
  size_t raster = 0;  // where the pixels start
};

// The header, up to the raster; the pixels are OpenCV's.
class PgmHeaderParser {
 public:
  PgmHeaderParser(const fs::path& file, const std::string& data) : file_(file), data_(data) {}

  // `data` starts with P5 (binary) or P2.
  PgmHeader Parse(bool binary) {
    PgmHeader pgm;
    pgm.binary = binary;
    pos_ = 2;
    if (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#') {
      Fail(file_, "bad magic number '" + Printable(data_.substr(0, 3)) +
                      "' (expected P5 or P2, a grey PGM, or a PNG)");
    }
    pgm.width = HeaderNumber("width", 1, 1 << 30);
    pgm.height = HeaderNumber("height", 1, 1 << 30);
    pgm.maxval = HeaderNumber("maxval", 1, 65535);
    CheckSize(file_, pgm.width, pgm.height);
    if (pgm.binary) {
      // Exactly one whitespace character ends the header.
      const std::uint64_t count = std::uint64_t(pgm.width) * pgm.height;
      if (pos_ >= data_.size()) {
        Fail(file_, "truncated image: 0 of " + std::to_string(count) + " pixels");
      }
      if (!IsSpace(data_[pos_])) Fail(file_, "malformed header: no whitespace after maxval");
      ++pos_;
      const std::uint64_t available = (data_.size() - pos_) / (pgm.maxval > 255 ? 2 : 1);
      if (available < count) {
        Fail(file_, "truncated image: " + std::to_string(available) + " of " +
                        std::to_string(count) + " pixels");
      }
    }
    pgm.raster = pos_;
    return pgm;
  }

 private:
  void SkipSpaceAndComments() {
    while (pos_ < data_.size()) {
      if (IsSpace(data_[pos_])) {
        ++pos_;
      } else if (data_[pos_] == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n' && data_[pos_] != '\r') ++pos_;
      } else {
        break;
      }
    }
  }

  // A decimal number at pos_, at most `max`.
  int Number(const std::string& what, int max) {
    const size_t start = pos_;
    long long value = 0;
    while (pos_ < data_.size() && data_[pos_] >= '0' && data_[pos_] <= '9') {
      value = value * 10 + (data_[pos_] - '0');
      if (value > max) Fail(file_, what + " is too large (at most " + std::to_string(max) + ")");
      ++pos_;
    }
    if (pos_ == start || (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#')) {
      size_t end = pos_;
      while (end < data_.size() && !IsSpace(data_[end]) && end - start < 20) ++end;
      Fail(file_, "malformed " + what + " '" + Printable(data_.substr(start, end - start)) +
                      "' (expected a non-negative integer)");
    }
    return static_cast<int>(value);
  }

  int HeaderNumber(const char* what, int min, int max) {
    const bool spaced = pos_ < data_.size() && (IsSpace(data_[pos_]) || data_[pos_] == '#');
    SkipSpaceAndComments();
    if (pos_ >= data_.size()) Fail(file_, std::string("truncated header: no ") + what);
    if (!spaced) Fail(file_, std::string("malformed header: no whitespace before ") + what);
    const int value = Number(what, max);
    if (value < min) Fail(file_, std::string(what) + " must be at least " + std::to_string(min));
    return value;
  }

  const fs::path& file_;
  const std::string& data_;
  size_t pos_ = 0;
};

// ---------------------------------------------------------------- PNG header

constexpr char kPngSignature[] = "\x89PNG\r\n\x1a\n";

std::uint32_t BigEndian32(const std::string& data, size_t at) {
  std::uint32_t v = 0;
  for (size_t i = 0; i < 4; ++i) v = (v << 8) | static_cast<unsigned char>(data[at + i]);
  return v;
}

// Checks the size and the colour type in a PNG's IHDR chunk.
void CheckPngHeader(const fs::path& file, const std::string& data) {
  if (data.size() < 33) {
    Fail(file, "truncated PNG header (" + std::to_string(data.size()) + " bytes)");
  }
  if (BigEndian32(data, 8) != 13 || data.compare(12, 4, "IHDR") != 0) {
    Fail(file, "malformed PNG header: it does not start with IHDR");
  }
  const std::uint32_t width = BigEndian32(data, 16);
  const std::uint32_t height = BigEndian32(data, 20);
  if (width < 1 || height < 1 || width > INT_MAX || height > INT_MAX) {
    Fail(file, "malformed PNG header: " + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels");
  }
  CheckSize(file, width, height);
  const int color_type = static_cast<unsigned char>(data[25]);
  if (color_type != 0) {
    Fail(file, "PNG colour type " + std::to_string(color_type) +
                   " is not supported (expected a grey image, colour type 0)");
  }
}

// ---------------------------------------------------------------- pixels

// The pixels, decoded by OpenCV as they are (8- or 16-bit, one channel).
cv::Mat Decode(const fs::path& file, const std::string& data) {
  if (data.size() > size_t(INT_MAX)) {
    Fail(file, "file too large (" + std::to_string(data.size()) + " bytes)");
  }
  const cv::Mat bytes(1, static_cast<int>(data.size()), CV_8UC1, const_cast<char*>(data.data()));
  cv::Mat image;
  try {
    image = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    Fail(file, "cannot decode the pixels: " + e.err);
  }
  if (image.empty()) Fail(file, "cannot decode the pixels (truncated or malformed)");
  if (image.type() != CV_8UC1 && image.type() != CV_16UC1) {
    Fail(file, "decoded with " + std::to_string(image.channels()) +
                   " channels (expected one grey channel)");
  }
  return image;
}

int DecodedAt(const cv::Mat& image, int row, int column) {
  return image.depth() == CV_16U ? image.at<std::uint16_t>(row, column)
                                 : image.at<std::uint8_t>(row, column);
}

// For each value OpenCV can decode, the PGM's own value (-1: none, above
// maxval). OpenCV returns binary values as they are but scales ASCII ones to
// 0..255 when maxval < 255; decoding the values 0..maxval once, in the file's
// own format, tells which is which, so that the shade is exactly value /
// maxval as map_server computes it.
std::vector<int> PgmValueOfDecoded(const fs::path& file, const PgmHeader& pgm) {
  std::string strip = std::string(pgm.binary ? "P5" : "P2") + "\n" +
                      std::to_string(pgm.maxval + 1) + " 1\n" + std::to_string(pgm.maxval) + "\n";
  for (int v = 0; v <= pgm.maxval; ++v) {
    if (!pgm.binary) {
      strip += std::to_string(v) + "\n";
    } else if (pgm.maxval > 255) {
      strip += {static_cast<char>(v >> 8), static_cast<char>(v & 0xff)};
    } else {
      strip += static_cast<char>(v);
    }
  }
  const cv::Mat decoded = Decode(file, strip);
  std::vector<int> value(decoded.depth() == CV_16U ? 65536 : 256, -1);
  for (int v = 0; v <= pgm.maxval; ++v) value[DecodedAt(decoded, 0, v)] = v;
  return value;
}

MapImage ReadPgm(const fs::path& file, bool binary, std::string& data) {
  const PgmHeader pgm = PgmHeaderParser(file, data).Parse(binary);
  // OpenCV reads a character past each ASCII value: one at the very end of
  // the file would read as truncated.
  if (!pgm.binary && !IsSpace(data.back())) data += '\n';
  const cv::Mat decoded = Decode(file, data);
  if (decoded.cols != pgm.width || decoded.rows != pgm.height) {
    Fail(file, "decoded as " + std::to_string(decoded.cols) + " x " + std::to_string(decoded.rows) +
                   " pixels, not as the header says");
  }
  const std::vector<int> value = PgmValueOfDecoded(file, pgm);
  MapImage image{pgm.width, pgm.height, pgm.maxval, {}};
  image.values.resize(std::size_t(pgm.width) * pgm.height);
  for (int r = 0; r < pgm.height; ++r) {
    for (int c = 0; c < pgm.width; ++c) {
      const int decoded_value = DecodedAt(decoded, r, c);
      const int v = value[decoded_value];
      if (v < 0) {
        Fail(file, "pixel value " + std::to_string(decoded_value) + " at row " + std::to_string(r) +
                       ", column " + std::to_string(c) + " exceeds maxval " +
                       std::to_string(pgm.maxval));
      }
      image.values[std::size_t(r) * pgm.width + c] = static_cast<std::uint16_t>(v);
    }
  }
  return image;
}

MapImage ReadPng(const fs::path& file, const std::string& data) {
  CheckPngHeader(file, data);
  const cv::Mat decoded = Decode(file, data);
  // 16 bits stay 16; OpenCV widens 1, 2 and 4 to 8 by repeating the bits, so
  // that the shade is the same.
  const int maxval = decoded.depth() == CV_16U ? 65535 : 255;
  MapImage image{decoded.cols, decoded.rows, maxval, {}};
  image.values.resize(decoded.total());
  for (int r = 0; r < decoded.rows; ++r) {
    for (int c = 0; c < decoded.cols; ++c) {
      image.values[std::size_t(r) * decoded.cols + c] =
          static_cast<std::uint16_t>(DecodedAt(decoded, r, c));
    }
  }
  return image;
}

}  // namespace

MapImage ReadMapImage(const fs::path& path) {
  std::string data;
  try {
    data = ReadFile(path, "image");
  } catch (const FileError& e) {
    throw MapError(e.what());
  }
  if (data.size() < 2) Fail(path, "truncated header (" + std::to_string(data.size()) + " bytes)");
  if (data.compare(0, 8, kPngSignature, 8) == 0) return ReadPng(path, data);
  if (data[0] == 'P' && (data[1] == '5' || data[1] == '2')) {
    return ReadPgm(path, data[1] == '5', data);
  }
  Fail(path, "bad magic number '" + Printable(data.substr(0, 2)) +
                 "' (expected P5 or P2, a grey PGM, or a PNG)");
}

}  // namespace evacsim::engine
