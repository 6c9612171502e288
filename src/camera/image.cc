#include "camera/image.h"

#include <jpeglib.h>
#include <png.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>
#include <vector>

#include "camera/foreign_calibration.h"
#include "common/error.h"

namespace omninav {

cv::Mat to_gray8(const cv::Mat& image) {
  cv::Mat gray = image;
  if (gray.channels() == 3) cv::cvtColor(gray, gray, cv::COLOR_BGR2GRAY);
  if (gray.channels() == 4) cv::cvtColor(gray, gray, cv::COLOR_BGRA2GRAY);
  if (gray.depth() != CV_8U)
    gray.convertTo(gray, CV_8U, gray.depth() == CV_16U ? 1.0 / 256.0 : 1.0);
  return gray;
}

namespace {

bool is_jpeg(std::string_view bytes) {
  return bytes.substr(0, 2) == "\xFF\xD8";
}

uint32_t big_endian_u32(std::string_view bytes, size_t at) {
  uint32_t v = 0;
  for (size_t k = 0; k < 4; ++k) v = (v << 8) | static_cast<unsigned char>(bytes[at + k]);
  return v;
}

// Dimensions read from a header, before anything is allocated for the pixels.
std::string size_problem(const char* format, double width_px, double height_px) {
  const std::string problem = image_size_problem(width_px, height_px);
  return problem.empty() ? "" : std::string(format) + " image size: " + problem;
}

// The image data of a PNG (its IDAT chunks' bytes, in order) inflated to the end and thrown away:
// a damaged zlib stream under a valid CRC is told here, in one line, instead of by libpng's own
// message on stderr before OpenCV gives up.
class IdatCheck {
 public:
  IdatCheck() { ok_ = inflateInit(&z_) == Z_OK; }
  ~IdatCheck() { inflateEnd(&z_); }
  IdatCheck(const IdatCheck&) = delete;
  IdatCheck& operator=(const IdatCheck&) = delete;

  void add(const char* data, uint32_t length) {
    if (!ok_ || ended_) return;
    z_.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data));
    z_.avail_in = length;
    while (z_.avail_in > 0 && ok_ && !ended_) {
      unsigned char sink[16384];
      z_.next_out = sink;
      z_.avail_out = sizeof sink;
      const int status = inflate(&z_, Z_NO_FLUSH);
      ended_ = status == Z_STREAM_END;
      ok_ = status == Z_OK || ended_;
      if (!ok_ && z_.msg) why_ = z_.msg;
    }
  }
  // Empty when the stream inflated to its end.
  std::string problem() const {
    if (!ok_)
      return "damaged PNG (its image data does not inflate" +
             (why_.empty() ? std::string() : ": " + why_) + ")";
    if (!ended_) return "damaged PNG (its image data ends before its compressed stream does)";
    return "";
  }

 private:
  z_stream z_{};
  bool ok_ = false, ended_ = false;
  std::string why_;
};

// libpng's first complaint about a PNG, read through to its end with libpng's own handlers: an
// error (a bad IHDR, filter byte or interlace method, short image data, an unknown critical chunk)
// or a warning (too much image data, a truncated ancillary chunk). OpenCV's decoder lets libpng
// print these to stderr, and decodes what it can after a warning; read here first, they are the
// file's one-line error. Empty when libpng reads it without a word.
struct PngComplaint {
  std::string message;
  std::jmp_buf jump;
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* c = static_cast<PngComplaint*>(png_get_error_ptr(png));
  if (c->message.empty()) c->message = message;
  std::longjmp(c->jump, 1);
}

// A warning about an ancillary chunk ("iCCP: known incorrect sRGB profile", "zTXt: truncated":
// its name's first letter lower case) says nothing of the pixels: the image is decoded without
// those chunks (png_critical_chunks). Any other warning is damage.
void on_png_warning(png_structp png, png_const_charp message) {
  auto* c = static_cast<PngComplaint*>(png_get_error_ptr(png));
  const std::string_view m(message);
  const bool ancillary =
      m.size() > 5 && m[4] == ':' && std::islower(static_cast<unsigned char>(m[0]));
  if (!ancillary && c->message.empty()) c->message = message;
}

struct PngSource {
  std::string_view bytes;
  size_t at = 0;
};

void read_png_bytes(png_structp png, png_bytep out, png_size_t length) {
  auto* s = static_cast<PngSource*>(png_get_io_ptr(png));
  if (length > s->bytes.size() - s->at) png_error(png, "Read past the end of the file");
  std::memcpy(out, s->bytes.data() + s->at, length);
  s->at += length;
}

// What a read changes between setjmp and a longjmp lives on the heap (automatic variables changed
// there are indeterminate after the jump).
struct PngRead {
  PngComplaint complaint;
  PngSource source;
  std::vector<png_byte> row;
  bool done = false;
};

std::string libpng_complaint(std::string_view bytes) {
  const auto r = std::make_unique<PngRead>();
  r->source.bytes = bytes;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &r->complaint, on_png_error, on_png_warning);
  if (!png) return "";
  png_infop info = png_create_info_struct(png);
  if (info && setjmp(r->complaint.jump) == 0) {
    png_set_read_fn(png, &r->source, read_png_bytes);
    png_read_info(png, info);
    const int passes = png_set_interlace_handling(png);
    png_read_update_info(png, info);
    r->row.resize(png_get_rowbytes(png, info));
    const png_uint_32 height = png_get_image_height(png, info);
    for (int pass = 0; pass < passes; ++pass) {
      for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, r->row.data(), nullptr);
    }
    png_read_end(png, info);
    r->done = true;
  }
  png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  if (!r->done && r->complaint.message.empty()) r->complaint.message = "unreadable";
  return r->complaint.message;
}

// A checked PNG (png_problem) with only its critical chunks (IHDR, PLTE, IDAT, IEND): what OpenCV
// decodes, so that libpng has nothing to say about the ancillary ones (colour profiles, text,
// transparency: a grey image needs none of them) on stderr.
std::string png_critical_chunks(std::string_view bytes) {
  std::string out(bytes.substr(0, 8));
  for (size_t at = 8; at + 12 <= bytes.size();) {
    const size_t length = big_endian_u32(bytes, at);
    const char first = bytes[at + 4];
    if (std::isupper(static_cast<unsigned char>(first))) out.append(bytes.substr(at, 12 + length));
    if (bytes.substr(at + 4, 4) == "IEND") break;
    at += 12 + length;
  }
  return out;
}

// PNG: the signature, then chunks (length, type, data, CRC over type and data) up to IEND; the
// first is IHDR, whose first 8 bytes are the width and height.
std::string png_problem(std::string_view bytes) {
  if (bytes.size() >= 24 && bytes.substr(12, 4) == "IHDR") {
    const std::string problem =
        size_problem("PNG", big_endian_u32(bytes, 16), big_endian_u32(bytes, 20));
    if (!problem.empty()) return problem;
  }
  size_t at = 8;
  IdatCheck idat;
  while (true) {
    if (at + 8 > bytes.size()) return "truncated PNG (it ends before its IEND chunk)";
    const uint32_t length = big_endian_u32(bytes, at);
    const std::string type(bytes.substr(at + 4, 4));
    if (length > 0x7FFFFFFFu || at + 12 + length > bytes.size()) {
      return "truncated PNG (it ends inside its '" + type + "' chunk)";
    }
    const auto* data = reinterpret_cast<const Bytef*>(bytes.data() + at + 4);
    const uLong crc = crc32(crc32(0L, Z_NULL, 0), data, length + 4);
    if (crc != big_endian_u32(bytes, at + 8 + length)) {
      return "damaged PNG (the CRC of its '" + type + "' chunk does not match)";
    }
    if (type == "IDAT") idat.add(bytes.data() + at + 8, length);
    if (type == "IEND") {
      const std::string problem = idat.problem();
      if (!problem.empty()) return problem;
      const std::string complaint = libpng_complaint(bytes);
      return complaint.empty() ? "" : "damaged PNG (" + complaint + ")";
    }
    at += 12 + length;
  }
}

// A JPEG's frame size, from its first start-of-frame segment (markers C0-CF but for C4, C8, CC:
// length, precision, height, width); nullopt when the segments end before one.
std::optional<std::pair<double, double>> jpeg_frame_size(std::string_view bytes) {
  const auto u8 = [&](size_t k) { return static_cast<unsigned char>(bytes[k]); };
  size_t at = 2;
  while (at + 9 <= bytes.size() && u8(at) == 0xFF) {
    const unsigned char marker = u8(at + 1);
    const size_t length = (u8(at + 2) << 8) | u8(at + 3);
    if (marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC) {
      return std::pair<double, double>((u8(at + 7) << 8) | u8(at + 8),
                                       (u8(at + 5) << 8) | u8(at + 6));
    }
    at += 2 + length;
  }
  return std::nullopt;
}

// JPEG: a frame size within bounds, and the end-of-image marker, possibly followed by a little
// padding.
std::string jpeg_problem(std::string_view bytes) {
  if (const auto size = jpeg_frame_size(bytes)) {
    const std::string problem = size_problem("JPEG", size->first, size->second);
    if (!problem.empty()) return problem;
  }
  constexpr size_t kMaxTrailingBytes = 4096;
  const size_t from = bytes.size() > kMaxTrailingBytes ? bytes.size() - kMaxTrailingBytes : 0;
  const size_t eoi = bytes.rfind("\xFF\xD9");
  if (eoi == std::string_view::npos || eoi < from) {
    return "truncated JPEG (no end-of-image marker)";
  }
  return "";
}

// The header both PGM forms begin with, "Px width height maxval", read from `in`: its problem, or
// "" with `in` just past maxval.
struct PgmHeader {
  long width = 0, height = 0, maxval = 0;
};
std::string pgm_header_problem(std::istream& in, const char* form, PgmHeader* h) {
  std::string magic;
  in >> magic >> h->width >> h->height >> h->maxval;
  if (!in || h->width <= 0 || h->height <= 0 || h->maxval <= 0 || h->maxval > 65535) {
    return std::string("malformed PGM header (expected '") + form + " width height maxval')";
  }
  return size_problem("PGM", h->width, h->height);
}

// Binary PGM (P5): "P5 width height maxval" and one whitespace byte, then the pixels.
std::string pgm_problem(std::string_view bytes) {
  std::istringstream header{std::string(bytes.substr(0, 256))};
  PgmHeader h;
  const std::string problem = pgm_header_problem(header, "P5", &h);
  if (!problem.empty()) return problem;
  const long width = h.width, height = h.height, maxval = h.maxval;
  const auto pixels_at = static_cast<size_t>(header.tellg()) + 1;
  const size_t pixel_bytes = static_cast<size_t>(width) * height * (maxval > 255 ? 2 : 1);
  if (bytes.size() < pixels_at + pixel_bytes) return "truncated PGM (fewer pixels than its header)";
  return "";
}

// A plain (ASCII) PGM, P2: its header, then width x height samples, each at most maxval. OpenCV's
// reader prints its own message on stderr for anything short or malformed (and for a last sample
// not followed by whitespace, which is valid: decode_grey_image adds the newline).
std::string plain_pgm_problem(std::string_view bytes) {
  std::istringstream in{std::string(bytes)};
  PgmHeader h;
  const std::string problem = pgm_header_problem(in, "P2", &h);
  if (!problem.empty()) return problem;
  for (long k = 0; k < h.width * h.height; ++k) {
    long v = -1;
    if (!(in >> v)) return "truncated PGM (fewer samples than its header)";
    if (v < 0 || v > h.maxval) return "malformed PGM (a sample beyond its maxval)";
  }
  return "";
}

// libjpeg decodes a damaged JPEG with a warning on stderr and grey where its data is missing: a
// camera image partly made up. Decoded here with an error manager that keeps libjpeg's message
// and refuses the image at its first warning or error.
struct JpegErrors {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX] = "";
};

[[noreturn]] void jpeg_fail(j_common_ptr cinfo) {
  auto* errors = reinterpret_cast<JpegErrors*>(cinfo->err);
  (*cinfo->err->format_message)(cinfo, errors->message);
  std::longjmp(errors->jump, 1);
}

void jpeg_message(j_common_ptr cinfo, int level) {
  if (level < 0) jpeg_fail(cinfo);  // a warning: corrupt data that libjpeg would paper over
}

void jpeg_silent(j_common_ptr) {}

// The JPEG as 8-bit grey; empty with `problem` set when libjpeg finds anything wrong.
// Decodes into *image; false when libjpeg gave up (its reason in errors->message). libjpeg's
// error exit longjmps back into this frame, so nothing here that changes after setjmp is a C++
// object with a destructor (the image lives in the caller's frame).
bool decode_jpeg_into(std::string_view bytes, JpegErrors* errors, cv::Mat* image) {
  jpeg_decompress_struct cinfo;
  cinfo.err = jpeg_std_error(&errors->mgr);
  errors->mgr.error_exit = jpeg_fail;
  errors->mgr.emit_message = jpeg_message;
  errors->mgr.output_message = jpeg_silent;
  if (setjmp(errors->jump)) {
    jpeg_destroy_decompress(&cinfo);
    return false;
  }
  jpeg_create_decompress(&cinfo);
  jpeg_mem_src(&cinfo, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&cinfo, TRUE);
  cinfo.out_color_space = JCS_GRAYSCALE;
  jpeg_start_decompress(&cinfo);
  image->create(static_cast<int>(cinfo.output_height), static_cast<int>(cinfo.output_width),
                CV_8UC1);
  while (cinfo.output_scanline < cinfo.output_height) {
    JSAMPROW row = image->ptr<unsigned char>(static_cast<int>(cinfo.output_scanline));
    jpeg_read_scanlines(&cinfo, &row, 1);
  }
  jpeg_finish_decompress(&cinfo);
  jpeg_destroy_decompress(&cinfo);
  return true;
}

cv::Mat decode_jpeg_grey(std::string_view bytes, std::string* problem) {
  JpegErrors errors;
  cv::Mat image;
  if (!decode_jpeg_into(bytes, &errors, &image)) {
    *problem = std::string("damaged JPEG (") + errors.message + ")";
    return {};
  }
  return image;
}

// The format a file's extension names, when its content is another (BMP, HDR, TIFF, EXR inside
// a .png reached OpenCV's sniffing decoders, whose messages went to stderr and one of which tried
// a 10.8 GB allocation for a 153-byte HDR header); empty when they agree or the extension is not
// one omninav names.
std::string extension_problem(std::string_view bytes, std::string ext) {
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto starts = [&](std::string_view magic) {
    return bytes.substr(0, magic.size()) == magic;
  };
  const bool pnm = bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '6';
  const auto named = [&](const char* format, bool agrees) {
    return agrees ? std::string()
                  : std::string("not a ") + format + " file (its first bytes are not " + format +
                        "'s signature)";
  };
  if (ext == ".png") return named("PNG", starts("\x89PNG\r\n\x1a\n"));
  if (ext == ".jpg" || ext == ".jpeg") return named("JPEG", is_jpeg(bytes));
  if (ext == ".pgm" || ext == ".pbm" || ext == ".ppm" || ext == ".pnm") return named("PNM", pnm);
  if (ext == ".bmp") return named("BMP", starts("BM"));
  if (ext == ".tif" || ext == ".tiff") {
    return named("TIFF",
                 starts(std::string_view("II*\0", 4)) || starts(std::string_view("MM\0*", 4)));
  }
  return "";
}

}  // namespace

std::string image_bytes_problem(std::string_view bytes) {
  if (bytes.empty()) return "empty file";
  if (bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return png_problem(bytes);
  if (is_jpeg(bytes)) return jpeg_problem(bytes);
  if (bytes.substr(0, 2) == "P5") return pgm_problem(bytes);
  if (bytes.substr(0, 2) == "P2") return plain_pgm_problem(bytes);
  return "";
}

cv::Mat read_grey_image(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw_input_error(name, 0, "", "no such file");
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw_input_error(name, 0, "", "cannot read file: " + ec.message());
  if (size > kMaxImageFileBytes) {
    throw_input_error(
        name, 0, "",
        "larger than " + std::to_string(kMaxImageFileBytes >> 20) + " MiB: not a camera image");
  }
  std::ifstream in(file, std::ios::binary);
  std::vector<char> bytes(static_cast<size_t>(size));
  if (!in || !in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()))) {
    throw_input_error(name, 0, "", "cannot read file");
  }
  const std::string_view content(bytes.data(), bytes.size());
  if (!content.empty()) {
    const std::string problem = extension_problem(content, file.extension().string());
    if (!problem.empty()) throw_input_error(name, 0, "", problem);
  }
  return decode_grey_image(content, name);
}

cv::Mat decode_grey_image(std::string_view bytes, const std::string& display_name) {
  const std::string problem = image_bytes_problem(bytes);
  if (!problem.empty()) throw_input_error(display_name, 0, "", problem);
  if (is_jpeg(bytes)) {  // JPEG: decoded strictly (decode_jpeg_grey)
    std::string jpeg_problem;
    cv::Mat jpeg = decode_jpeg_grey(bytes, &jpeg_problem);
    if (jpeg.empty()) throw_input_error(display_name, 0, "", jpeg_problem);
    return jpeg;
  }
  cv::Mat image;
  const bool png = bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8);
  // A plain PGM whose last sample ends the file is valid; OpenCV's reader wants whitespace after
  // it.
  const bool plain_pgm =
      bytes.substr(0, 2) == "P2" && !std::isspace(static_cast<unsigned char>(bytes.back()));
  const std::string copy = png         ? png_critical_chunks(bytes)
                           : plain_pgm ? std::string(bytes) + "\n"
                                       : std::string();
  if (png || plain_pgm) bytes = copy;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception&) {
    image.release();  // OpenCV refuses some malformed headers by throwing
  }
  if (image.empty()) throw_input_error(display_name, 0, "", "cannot decode image");
  return image;
}

}  // namespace omninav
