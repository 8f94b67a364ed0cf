#include "scene/builtin.h"

#include "scene/builtin_family.h"

namespace rt {
namespace {

// The families in listing order; the first scene of the first family is the default.
const builtin::Family* const kFamilies[] = {&builtin::kCornellFamily, &builtin::kSmallCornellFamily,
                                             &builtin::kManyLightsFamily};

}  // namespace

const std::vector<BuiltinSceneInfo>& builtinScenes() {
    static const std::vector<BuiltinSceneInfo> all = [] {
        std::vector<BuiltinSceneInfo> list;
        for (const builtin::Family* family : kFamilies)
            list.insert(list.end(), family->scenes().begin(), family->scenes().end());
        return list;
    }();
    return all;
}

bool makeBuiltinScene(const std::string& name, Scene& out) {
    for (const builtin::Family* family : kFamilies) {
        Scene scene;  // built fresh so nothing of out's old contents survives
        if (family->make(name, scene)) {
            out = std::move(scene);
            return true;
        }
    }
    return false;
}

}  // namespace rt
