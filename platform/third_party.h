// Around a third-party single-file library compiled into one of our objects (stb's): its
// code warns under our -Wall -Wextra -Wshadow, and those warnings are not ours to fix.
//   RT_THIRD_PARTY_BEGIN
//   #include <stb/stb_image.h>
//   RT_THIRD_PARTY_END
#pragma once

#if defined(__GNUC__)
#define RT_THIRD_PARTY_BEGIN                                          \
    _Pragma("GCC diagnostic push")                                    \
    _Pragma("GCC diagnostic ignored \"-Wunused-function\"")           \
    _Pragma("GCC diagnostic ignored \"-Wshadow\"")                    \
    _Pragma("GCC diagnostic ignored \"-Wsign-compare\"")              \
    _Pragma("GCC diagnostic ignored \"-Wmissing-field-initializers\"")
#define RT_THIRD_PARTY_END _Pragma("GCC diagnostic pop")
#else
#define RT_THIRD_PARTY_BEGIN
#define RT_THIRD_PARTY_END
#endif
