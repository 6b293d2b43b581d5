/* Symbol visibility for libtofu's public functions. The library is built
   with -fvisibility=hidden: only what is marked TOFU_API is exported. */
#ifndef TOFU_EXPORT_H
#define TOFU_EXPORT_H

#if defined(_WIN32)
#  if defined(TOFU_BUILDING_LIBRARY)
#    define TOFU_API __declspec(dllexport)
#  else
#    define TOFU_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) || defined(__clang__)
#  define TOFU_API __attribute__((visibility("default")))
#else
#  define TOFU_API
#endif

#endif /* TOFU_EXPORT_H */
