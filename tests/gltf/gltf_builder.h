// Forwarding header for test files written before the builder moved to tests/support (one builder):
// include "support/gltf_builder.h" instead. Remove once no branch includes this path.
#pragma once

#include "support/gltf_builder.h"
