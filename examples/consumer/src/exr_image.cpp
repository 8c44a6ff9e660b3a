#include "exr_image.hpp"

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfOutputFile.h>

#include <stdexcept>

namespace consumer {

void write_rgba_exr(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgba) {
  if (rgba.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4)
    throw std::runtime_error(path.string() + ": image size does not match its pixels");
  try {
    Imf::Header header(width, height);
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer frame;
    const char* names[4] = {"R", "G", "B", "A"};
    const std::size_t pixel = 4 * sizeof(float);
    for (int c = 0; c < 4; ++c) {
      header.channels().insert(names[c], Imf::Channel(Imf::FLOAT));
      // OpenEXR's slices take a non-const base pointer even for writing.
      char* base = reinterpret_cast<char*>(const_cast<float*>(rgba.data() + c));
      frame.insert(names[c], Imf::Slice(Imf::FLOAT, base, pixel, pixel * static_cast<std::size_t>(width)));
    }
    Imf::OutputFile file(path.c_str(), header);
    file.setFrameBuffer(frame);
    file.writePixels(height);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

}  // namespace consumer
