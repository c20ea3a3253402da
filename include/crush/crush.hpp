// crush/crush.hpp: the umbrella header; includes every public part of the library.
// For compile time, prefer the headers of the parts you use.
#pragma once

#include <crush/config.hpp>

#include <crush/core/error.hpp>
#include <crush/core/random.hpp>
#include <crush/core/vec3.hpp>

#include <crush/strength/bond_strengths.hpp>
#include <crush/strength/concepts.hpp>
#include <crush/strength/distributions.hpp>
#include <crush/strength/sampling.hpp>

#include <crush/agglomerate/agglomerate.hpp>
#include <crush/agglomerate/bonds.hpp>
#include <crush/agglomerate/cell_list.hpp>
#include <crush/agglomerate/concepts.hpp>
#include <crush/agglomerate/connectivity.hpp>
#include <crush/agglomerate/flaws.hpp>
#include <crush/agglomerate/mesh_shape.hpp>
#include <crush/agglomerate/orientation.hpp>
#include <crush/agglomerate/packing.hpp>
#include <crush/agglomerate/shapes.hpp>

#include <crush/contact/concepts.hpp>
#include <crush/contact/failure.hpp>
#include <crush/contact/hertz_mindlin.hpp>
#include <crush/contact/kinematics.hpp>
#include <crush/contact/linear_friction.hpp>
#include <crush/contact/material.hpp>
#include <crush/contact/parallel_bond.hpp>
#include <crush/contact/yade_cohesive.hpp>

#include <crush/solve/bond_set.hpp>
#include <crush/solve/features.hpp>
#include <crush/solve/fire.hpp>
#include <crush/solve/integrators.hpp>
#include <crush/solve/neighbors.hpp>
#include <crush/solve/scene.hpp>
#include <crush/solve/time_step.hpp>
#include <crush/solve/yade_cohesive_batch.hpp>

#include <crush/fixture/configured_test.hpp>
#include <crush/fixture/diametral_test.hpp>
#include <crush/fixture/observers.hpp>

#include <crush/stats.hpp>

#include <crush/io/agglomerate_csv.hpp>
#include <crush/io/csv.hpp>
#include <crush/io/mesh_io.hpp>
#include <crush/io/text.hpp>
#include <crush/io/vtk.hpp>
