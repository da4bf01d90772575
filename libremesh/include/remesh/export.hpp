#pragma once
/// @file export.hpp
/// @brief REMESH_API marks what libremesh exports: the classes and functions
/// declared in include/remesh/. The library is compiled with hidden
/// visibility, so everything else (the internals under src/) stays private
/// to it, and its symbol table is its public API.

#if defined(__GNUC__) || defined(__clang__)
#define REMESH_API __attribute__((visibility("default")))
#else
#define REMESH_API
#endif
