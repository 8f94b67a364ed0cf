// The line-by-line check of an OBJ file that tinyobjloader (Debian's 2.0.0rc10) does
// not make: it reads "nan", "inf" and garbage words as 0, lets out-of-range and
// negative indices through, and keeps a face's vertex count only modulo 256. This scan
// runs first, so the library only ever sees input known to be good.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "scene/tokens.h"

namespace rt {

struct ObjScan {
    std::vector<uint32_t> faceSizes;  // vertices of each face, in file order
    std::vector<int> faceLines;       // line of each face, for messages
    // Each distinct `usemtl` name with the line of its first use.
    std::vector<std::pair<std::string, int>> materialUses;
};

// Throws InputError "FILE:LINE: problem" for a non-finite or malformed number in
// v/vn/vt, the wrong count of them, an index that is 0, malformed, or out of range
// (negative ones counted back from the elements defined so far, as the OBJ spec says;
// positive ones may refer forward), or a face of fewer than 3 vertices;
// "FILE: no faces" when there is none. Unsupported statements are ignored with one
// warning per kind.
ObjScan scanObj(const TextFile& file, std::vector<std::string>& warnings);

}  // namespace rt
