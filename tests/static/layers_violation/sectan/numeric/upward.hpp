// A deliberate violation for static.layers_rejects: numeric (layer 1) including the engine.
#pragma once
#include <sectan/engine/engine.hpp>
