// Tangential contact force laws: pure functions of the tangential relative
// velocity v_t [m/s] at the contact point (rotation included) and of the
// clamped normal force F_n >= 0 [N] (and, for a law with kHistory, of the
// contact's tangential displacement, which it updates). They return the force
// on the grain whose relative velocity is v_t.
//
// Keywords (model/model.hpp registers them): haff_werner, cundall_strack,
// frictionless.
#pragma once

#include "shakedem/model/laws/cundall_strack.hpp"
#include "shakedem/model/laws/frictionless.hpp"
#include "shakedem/model/laws/haff_werner.hpp"
