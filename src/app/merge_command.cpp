// render merge FILE.film... -o OUT...: adds films of disjoint sample ranges of the
// same scene and settings. Integer sums, so any order gives the same bits as one render.
#include <cstdio>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/outputs.h"
#include "scene/input_error.h"

namespace rt {

int mergeCommand(int argc, char** argv) {
    std::vector<std::string> inputs, outputs;
    float exposure = 1.0f;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "-o" || arg == "--output") {
            if (i + 1 >= argc) throw InputError("merge: -o needs a value");
            outputs.push_back(argv[++i]);
        } else if (arg == "--exposure") {
            if (i + 1 >= argc) throw InputError("merge: --exposure needs a value");
            exposure = std::stof(argv[++i]);
        } else if (!arg.empty() && arg[0] == '-') {
            throw InputError("merge: unknown option '" + arg + "'");
        } else {
            inputs.push_back(arg);
        }
    }
    if (inputs.empty()) throw InputError("merge: no film files given (render merge A.film B.film -o OUT.png)");
    if (outputs.empty()) throw InputError("merge: no output given (-o OUT.png)");
    checkOutputs(outputs);

    // A film cut short within a pass has pixels with different sample ranges; its
    // samples line cannot say which, so it cannot be added to other films.
    auto whole = [&](const std::string& path, const FilmInfo& info) {
        if (inputs.size() > 1 && info.isPartial())
            throw InputError(path, 0, "a render stopped within a pass (some pixels hold more samples than "
                                      "others): resume it to its end first, or render that shard again");
    };
    FilmInfo merged;
    Film film = readFilmFile(inputs[0], merged);
    whole(inputs[0], merged);
    for (size_t i = 1; i < inputs.size(); ++i) {
        FilmInfo info;
        const Film part = readFilmFile(inputs[i], info);
        whole(inputs[i], info);
        if (info.fingerprint != merged.fingerprint)
            throw InputError(inputs[i], 0, "film of another scene or other settings than " + inputs[0]);
        if (part.width() != film.width() || part.height() != film.height())
            throw InputError(inputs[i], 0, "film of another resolution than " + inputs[0]);
        mergeSampleRanges(merged.samples, info.samples, inputs[i]);
        film.merge(part);
    }
    const std::string problem = writeOutputs(outputs, film, merged, exposure);
    if (!problem.empty()) {
        std::fprintf(stderr, "render: %s\n", problem.c_str());
        return 1;
    }
    std::string ranges;
    for (const auto& r : merged.samples) ranges += " [" + std::to_string(r.first) + ", " + std::to_string(r.second) + ")";
    std::fprintf(stderr, "merged %zu films: %dx%d, samples%s\n", inputs.size(), film.width(), film.height(),
                 ranges.c_str());
    return 0;
}

}  // namespace rt
