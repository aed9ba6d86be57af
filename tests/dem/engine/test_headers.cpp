// Every public engine header compiles on its own (each is included first in some TU; here all together).
#include "dem/particles.hpp"
#include "dem/contact/geometry.hpp"
#include "dem/contact/normal_hertz.hpp"
#include "dem/contact/damping_restitution.hpp"
#include "dem/contact/tangential_mindlin.hpp"
#include "dem/contact/effective.hpp"
#include "dem/contact/history.hpp"
#include "dem/contact/contact_model.hpp"
#include "dem/neighbor/cell_list.hpp"
#include "dem/neighbor/verlet_list.hpp"
#include "dem/integrate/velocity_verlet.hpp"
#include "dem/simulation.hpp"

#include <gtest/gtest.h>

TEST(EngineHeaders, Compile) { SUCCEED(); }
