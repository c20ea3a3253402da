// crush/crush.hpp: the umbrella header; includes every public part of the library.
// For compile time, prefer the headers of the parts you use.
#pragma once

#include <crush/config.hpp>
#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>
#include <crush/agglomerate/agglomerate.hpp>
#include <crush/io/csv.hpp>
#include <crush/strength/bond_strengths.hpp>
