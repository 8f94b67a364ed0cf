// A .scene of OBJ meshes placed by `instance` lines or, the same placements, by `mesh`
// lines: the tests of instanced meshes compare the two.
#pragma once
#include <string>
#include <vector>

#include "scene/load.h"
#include "scratch_dir.h"

namespace rt::test {

// header (camera, film, lights, ...), then "KEYWORD PLACEMENT" for each placement;
// written to dir as KEYWORD.scene and loaded.
inline Scene placedScene(const ScratchDir& dir, const std::string& keyword, const std::string& header,
                         const std::vector<std::string>& placements) {
    std::string text = header;
    for (const std::string& placement : placements) text += keyword + " " + placement + "\n";
    std::vector<std::string> warnings;
    return loadScene(dir.write(keyword + ".scene", text), warnings);
}

}  // namespace rt::test
