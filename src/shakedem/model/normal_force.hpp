// Normal contact force laws. Each is a pure function of the pair coefficients,
// the overlap xi [m] and its rate dxi/dt [m/s] (positive while the grains
// approach), returning the magnitude F_n [N] of the repulsion (positive pushes
// the grains apart). A thin struct holds the validated parameters.
//
// Keywords (model/model.hpp registers them): hertz_brilliantov, linear_dashpot.
#pragma once

#include "shakedem/model/contact_spec.hpp"
#include "shakedem/model/laws/hertz_brilliantov.hpp"
#include "shakedem/model/laws/linear_dashpot.hpp"
