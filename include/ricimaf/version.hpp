/// \file version.hpp
/// \brief Library version.
#pragma once

#define RICIMAF_VERSION_MAJOR 0
#define RICIMAF_VERSION_MINOR 1
#define RICIMAF_VERSION_PATCH 0
#define RICIMAF_VERSION_STRING "0.1.0"
