// Writing a finished (or interrupted) film to the requested outputs: images by
// extension, or `.film` files that keep the exact fixed-point state; or the images
// of a streamed render, band by band.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "perf/checksum.h"
#include "platform/image.h"
#include "render/film_file.h"

namespace rt {

// Throws InputError when a path has an unknown extension or cannot be written;
// called before rendering so a long render never ends in an unwritable folder.
void checkOutputs(const std::vector<std::string>& paths);

// "" or the first failure's message.
std::string writeOutputs(const std::vector<std::string>& paths, const Film& film, const FilmInfo& info,
                         float exposure);

bool isFilmPath(const std::string& path);

// The image outputs of a streamed render (render/streamed_render.h), fed its bands top
// to bottom, and the film checksum of what they held. finish() writes the rows no band
// brought (a render stopped early) black, and the files appear; until then, and for
// good after a failure, they are temporaries.
class StreamedOutputs {
public:
    StreamedOutputs(const std::vector<std::string>& paths, int width, int height, float exposure);
    bool addBand(const Film& band);  // false once an output failed
    std::string finish();            // "" or the first failure's message
    const std::string& error() const { return error_; }
    uint64_t checksum() const { return checksum_.value(); }

private:
    std::vector<std::unique_ptr<platform::ImageWriter>> writers_;
    perf::FilmChecksum checksum_;
    int height_, rowsDone_ = 0;
    std::string error_;
};

}  // namespace rt
