/// \file version.hpp
/// \brief Library version.
#pragma once

/// The library's major version (CMake's project version).
#define RICIMAF_VERSION_MAJOR 0
/// The library's minor version.
#define RICIMAF_VERSION_MINOR 1
/// The library's patch version.
#define RICIMAF_VERSION_PATCH 0
/// The version as text, "major.minor.patch".
#define RICIMAF_VERSION_STRING "0.1.0"
