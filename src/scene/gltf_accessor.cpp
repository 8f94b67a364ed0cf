#include "scene/gltf_accessor.h"

#include <cmath>
#include <cstring>

#include "scene/tiny_gltf_config.h"

#include "scene/input_error.h"

namespace rt {

namespace {

// The component types each use allows (spec 3.7.2.1).
const std::vector<int> kFloat = {TINYGLTF_COMPONENT_TYPE_FLOAT};
const std::vector<int> kUvTypes = {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                   TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT};
const std::vector<int> kIndexTypes = {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                      TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT};

// The bytes of one accessor's elements, found and checked: element i is at
// data + i * stride and holds components values of componentSize bytes.
struct ElementView {
    const unsigned char* data = nullptr;
    size_t count = 0;
    size_t stride = 0;
    int componentType = 0;
    int components = 0;
};

size_t componentSize(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_INT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

const char* componentName(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        default: return "an unknown component type";
    }
}

const char* typeName(int components) {
    switch (components) {
        case 1: return "SCALAR";
        case 2: return "VEC2";
        case 3: return "VEC3";
        default: return "VEC4";
    }
}

// Checks accessor `index` is of `components` components of one of `types` (normalized
// where `normalized`, except FLOAT) and lies inside its buffer view and buffer.
ElementView viewOf(const tinygltf::Model& model, int index, const std::string& what, int components,
                   const std::vector<int>& types, bool normalized) {
    if (index < 0 || size_t(index) >= model.accessors.size())
        throw InputError(what + ": accessor " + std::to_string(index) + " out of range (the file has " +
                         std::to_string(model.accessors.size()) + ")");
    const std::string where = what + ": accessors[" + std::to_string(index) + "]";
    const tinygltf::Accessor& a = model.accessors[size_t(index)];
    if (a.sparse.isSparse) throw InputError(where + ": sparse accessors are not supported");
    if (tinygltf::GetNumComponentsInType(uint32_t(a.type)) != components)
        throw InputError(where + ": type must be " + typeName(components));
    bool typeOk = false;
    for (const int t : types) typeOk = typeOk || a.componentType == t;
    if (!typeOk) throw InputError(where + ": component type " + componentName(a.componentType) + " is not allowed here");
    if (normalized && a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT && !a.normalized)
        throw InputError(where + ": integer texture coordinates must be normalized");
    if (a.bufferView < 0 || size_t(a.bufferView) >= model.bufferViews.size())
        throw InputError(where + ": bufferView " + std::to_string(a.bufferView) + " out of range (the file has " +
                         std::to_string(model.bufferViews.size()) + ")");
    const tinygltf::BufferView& v = model.bufferViews[size_t(a.bufferView)];
    const std::string viewWhere = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (v.buffer < 0 || size_t(v.buffer) >= model.buffers.size())
        throw InputError(where + ": " + viewWhere + ": buffer " + std::to_string(v.buffer) + " out of range");
    const size_t bufferSize = model.buffers[size_t(v.buffer)].data.size();
    if (v.byteOffset > bufferSize || v.byteLength > bufferSize - v.byteOffset)
        throw InputError(where + ": " + viewWhere + ": byteOffset " + std::to_string(v.byteOffset) + " + byteLength " +
                         std::to_string(v.byteLength) + " is past the end of its buffer (" +
                         std::to_string(bufferSize) + " bytes)");
    ElementView e;
    e.componentType = a.componentType;
    e.components = components;
    e.count = a.count;
    const size_t elementSize = componentSize(a.componentType) * size_t(components);
    e.stride = v.byteStride == 0 ? elementSize : v.byteStride;
    if (v.byteStride != 0 && (v.byteStride < elementSize || v.byteStride > 252))
        throw InputError(where + ": " + viewWhere + ": byteStride " + std::to_string(v.byteStride) +
                         " must be from the element's size (" + std::to_string(elementSize) + ") to 252");
    // In 64 bits even where size_t has 32 (armhf): count <= byteLength keeps the product
    // below 252 x 2^32.
    if (a.byteOffset > v.byteLength || a.count > v.byteLength ||
        (a.count > 0 && uint64_t(a.byteOffset) + uint64_t(e.stride) * (a.count - 1) + elementSize > v.byteLength))
        throw InputError(where + ": " + std::to_string(a.count) + " elements from byteOffset " +
                         std::to_string(a.byteOffset) + " run past the end of " + viewWhere + " (" +
                         std::to_string(v.byteLength) + " bytes)");
    e.data = model.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset;
    return e;
}

// Component c of element i, as a float (normalized integers to [0, 1]).
float component(const ElementView& e, size_t i, int c) {
    const unsigned char* p = e.data + i * e.stride + size_t(c) * componentSize(e.componentType);
    if (e.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return float(*p) / 255.0f;
    if (e.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t v;
        std::memcpy(&v, p, sizeof v);
        return float(v) / 65535.0f;
    }
    float v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

[[noreturn]] void failNotFinite(const std::string& what, int index, size_t element) {
    throw InputError(what + ": accessors[" + std::to_string(index) + "]: element " + std::to_string(element) +
                     " is not finite");
}

}  // namespace

std::vector<Vec3> readVec3Accessor(const tinygltf::Model& model, int accessor, const std::string& what) {
    const ElementView e = viewOf(model, accessor, what, 3, kFloat, false);
    std::vector<Vec3> out(e.count);
    for (size_t i = 0; i < e.count; ++i) {
        out[i] = Vec3(component(e, i, 0), component(e, i, 1), component(e, i, 2));
        if (!isFinite(out[i])) failNotFinite(what, accessor, i);
    }
    return out;
}

std::vector<Vec2> readUvAccessor(const tinygltf::Model& model, int accessor, const std::string& what) {
    const ElementView e = viewOf(model, accessor, what, 2, kUvTypes, true);
    std::vector<Vec2> out(e.count);
    for (size_t i = 0; i < e.count; ++i) {
        out[i] = Vec2(component(e, i, 0), component(e, i, 1));
        if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y)) failNotFinite(what, accessor, i);
    }
    return out;
}

std::vector<uint32_t> readIndexAccessor(const tinygltf::Model& model, int accessor, const std::string& what,
                                        size_t vertexCount) {
    const ElementView e = viewOf(model, accessor, what, 1, kIndexTypes, false);
    std::vector<uint32_t> out(e.count);
    for (size_t i = 0; i < e.count; ++i) {
        const unsigned char* p = e.data + i * e.stride;
        uint32_t v = 0;
        if (e.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) {
            v = *p;
        } else if (e.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
            uint16_t s;
            std::memcpy(&s, p, sizeof s);
            v = s;
        } else {
            std::memcpy(&v, p, sizeof v);
        }
        if (v >= vertexCount)
            throw InputError(what + ": accessors[" + std::to_string(accessor) + "]: index " + std::to_string(v) +
                             " (element " + std::to_string(i) + ") out of range (" + std::to_string(vertexCount) +
                             " vertices)");
        out[i] = v;
    }
    return out;
}

}  // namespace rt
