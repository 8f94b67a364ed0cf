// Image files out of the renderer. Input everywhere: w x h pixels of linear RGB
// radiance, 3 floats per pixel, row 0 the TOP of the image.
//
// Every writer writes PATH.tmp-<unique> in the same directory, a band of rows at a
// time, and renames that over PATH at the end, so a reader sees the old file or the
// new one, never a half-written one. Each returns "" on success or a one-line message
// naming the path ("cannot write out/x.png: Permission denied") and leaves no file
// behind on failure.
#pragma once
#include <memory>
#include <string>

namespace platform {

// One image file written in bands of rows, top band first, as a streamed render
// finishes them: only a band is ever held, whatever the image size. The formats and
// bytes are those of writeImage (which writes the whole image as one band).
enum class ImageFormat { Png, Ppm, Pfm, Unknown };
ImageFormat imageFormatOf(const std::string& path);  // by extension, as writeImage

class ImageWriter {
public:
    // Opens the temporary for path, w x h pixels (a format Unknown fails).
    ImageWriter(const std::string& path, ImageFormat format, int w, int h, float exposure = 1.0f);
    ~ImageWriter();  // removes the temporary unless finish() succeeded
    ImageWriter(const ImageWriter&) = delete;
    ImageWriter& operator=(const ImageWriter&) = delete;

    // The next `rows` rows below those written so far (3 floats a pixel, top row first).
    bool writeRows(int rows, const float* rgb);
    // The next `rows` rows all zero (black), cheaply: PPM and PFM leave them as a hole
    // in the file, which reads as zero bytes. Only black rows may follow.
    bool writeBlackRows(int rows);
    // After all h rows: closes the file and renames it over path.
    bool finish();
    // "" or the first failure's message; after a failure every call returns false.
    const std::string& error() const;

private:
    struct File;
    std::unique_ptr<File> file_;
};

// By extension, case-insensitive: .png, .ppm or .pfm; any other is an error.
// exposure scales the radiance for the 8-bit formats; PFM ignores it.
std::string writeImage(const std::string& path, int w, int h, const float* rgb, float exposure = 1.0f);

// 8-bit sRGB: byte = round(255 * linearToSrgb(exposure * linear)); non-finite values
// are written as 0. exposure must be finite and >= 0.
std::string writePng(const std::string& path, int w, int h, const float* rgb, float exposure = 1.0f);
std::string writePpm(const std::string& path, int w, int h, const float* rgb, float exposure = 1.0f);  // binary P6

// Linear float32 RGB, little-endian (scale -1.0), bottom row first as the format
// requires. Values, NaN and Inf included, are stored bit for bit.
std::string writePfm(const std::string& path, int w, int h, const float* rgb);

bool isSupportedImageExtension(const std::string& path);

// "" if writeImage could create path: its directory exists and lets us create a file,
// and path is not a directory, device or pipe (the writers refuse those too; a
// symbolic link at path is replaced, not written through). Probes with a temporary
// file it removes again.
std::string checkWritable(const std::string& path);

// Any other file written the same safe way (temporary, then rename): "" or a message.
std::string replaceFileContents(const std::string& path, const std::string& contents);

// IEC 61966-2-1 transfer curve; input clamped to [0,1] (NaN gives 0).
float linearToSrgb(float linear);

}  // namespace platform
