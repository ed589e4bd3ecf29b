#include "drlf/image/resample.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "drlf/util/error.h"

namespace drlf {

Image Resample(const Image& image, int width, int height, const std::string& filter) {
  if (image.empty()) ThrowInvalidArgument("Resample: empty image");
  if (width < 1 || height < 1 || width > (1 << 16) || height > (1 << 16))
    ThrowInvalidArgument("Resample: bad target size {}x{}", width, height);
  const Image src = image.ToLinearFloat();
  const int c = src.channels();
  OIIO::ImageBuf in(OIIO::ImageSpec(src.width(), src.height(), c, OIIO::TypeDesc::FLOAT),
                    const_cast<void*>(src.raw()));
  OIIO::ImageBuf out(OIIO::ImageSpec(width, height, c, OIIO::TypeDesc::FLOAT));
  if (!OIIO::ImageBufAlgo::resize(out, in, filter))
    ThrowInvalidArgument("Resample: {}", out.geterror());
  Image result(width, height, c);
  out.get_pixels(OIIO::ROI::All(), OIIO::TypeDesc::FLOAT, result.raw());
  return result;
}

}  // namespace drlf
