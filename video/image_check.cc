// Checks of an image file's bytes before and beside its decoding
// (video/clip.h): the size its header declares, and whether a JPEG decodes
// without damage (OpenCV's decoder fills a damaged JPEG's rest with grey and
// says nothing).
#include <csetjmp>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>

// (After <cstddef> and <cstdio>: jpeglib.h uses size_t and FILE unbidden.)
// clang-format off
#include <jpeglib.h>
// clang-format on

#include "core/error.h"
#include "video/clip.h"

namespace crashlab::video {
namespace {

// libjpeg's error manager, its fatal errors a longjmp back, its first
// message kept (a warning is a damaged stream: corrupt data, a premature end).
struct JpegErrors {
  jpeg_error_mgr manager;
  std::jmp_buf back;
  char message[JMSG_LENGTH_MAX];
};

void OnJpegError(j_common_ptr info) {
  JpegErrors* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->back, 1);
}

void OnJpegMessage(j_common_ptr info, int level) {
  JpegErrors* errors = reinterpret_cast<JpegErrors*>(info->err);
  if (level < 0 && errors->manager.num_warnings++ == 0) {
    (*info->err->format_message)(info, errors->message);
  }
}

// The JPEG in `bytes` decoded whole at an eighth of its size (every
// entropy-coded bit is still read): its first warning or error, else empty.
// Plain C state only between setjmp and longjmp.
std::string JpegDamage(std::string_view bytes) {
  jpeg_decompress_struct info;
  JpegErrors errors;
  errors.message[0] = '\0';
  info.err = jpeg_std_error(&errors.manager);
  errors.manager.error_exit = OnJpegError;
  errors.manager.emit_message = OnJpegMessage;
  jpeg_create_decompress(&info);
  if (setjmp(errors.back) != 0) {
    jpeg_destroy_decompress(&info);
    return errors.message[0] ? errors.message : "cannot be decoded";
  }
  jpeg_mem_src(&info, reinterpret_cast<const unsigned char*>(bytes.data()),
               static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  info.scale_num = 1;
  info.scale_denom = 8;
  info.dct_method = JDCT_IFAST;
  jpeg_start_decompress(&info);
  const JDIMENSION row_bytes = info.output_width * static_cast<JDIMENSION>(info.output_components);
  JSAMPARRAY row =
      (*info.mem->alloc_sarray)(reinterpret_cast<j_common_ptr>(&info), JPOOL_IMAGE, row_bytes, 1);
  while (info.output_scanline < info.output_height) jpeg_read_scanlines(&info, row, 1);
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return errors.manager.num_warnings > 0 ? errors.message : "";
}

}  // namespace

void CheckImageHeader(std::string_view h, const std::string& name) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(h[i]); };
  const auto be16 = [&](std::size_t i) {
    return (static_cast<long long>(byte(i)) << 8) | byte(i + 1);
  };
  long long width = -1, height = -1;
  const char* format = "";
  if (h.size() >= 24 && h.substr(0, 8) == "\x89PNG\r\n\x1a\n" && h.substr(12, 4) == "IHDR") {
    width = (be16(16) << 16) | be16(18);
    height = (be16(20) << 16) | be16(22);
    format = "PNG";
  } else if (h.size() >= 4 && byte(0) == 0xff && byte(1) == 0xd8) {
    // JPEG: marker segments up to the frame header (SOF0-SOF15 but DHT,
    // JPG and DAC), which holds the size.
    for (std::size_t i = 2; i + 9 < h.size();) {
      if (byte(i) != 0xff) break;
      const unsigned char m = byte(i + 1);
      if (m == 0xff) {
        ++i;
        continue;
      }
      if (m >= 0xc0 && m <= 0xcf && m != 0xc4 && m != 0xc8 && m != 0xcc) {
        height = be16(i + 5);
        width = be16(i + 7);
        format = "JPEG";
        break;
      }
      if (m == 0xda || m == 0xd9) break;  // the scan, or the end, before a frame header
      i += 2 + static_cast<std::size_t>(be16(i + 2));
    }
  }
  if (width < 0) return;
  if (width == 0 || height == 0 || width > 30000 || height > 30000 ||
      width * height > kMaxImagePixels) {
    throw core::InputError(name, 0, "",
                           std::string("its ") + format + " header declares " +
                               std::to_string(width) + " x " + std::to_string(height) +
                               " pixels; expected an image of 1-30000 px a side and at most " +
                               std::to_string(kMaxImagePixels / 1'000'000) +
                               " megapixels (not decoded)");
  }
}

void CheckJpegIntact(std::string_view bytes, const std::string& name) {
  if (bytes.size() < 2 || static_cast<unsigned char>(bytes[0]) != 0xff ||
      static_cast<unsigned char>(bytes[1]) != 0xd8) {
    return;
  }
  const std::string damage = JpegDamage(bytes);
  if (!damage.empty()) {
    throw core::InputError(name, 0, "",
                           "a damaged JPEG (libjpeg: " + damage +
                               "): its decoding would be partly grey; re-export the frame");
  }
}

}  // namespace crashlab::video
