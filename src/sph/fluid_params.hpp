#pragma once
// Constants of one fluid, derived once from the scene's SolverDef (sim/simulation.cpp).
#include <glm/vec3.hpp>

#include "buoy/scene.hpp"
#include "sph/kernels.hpp"
#include "sph/simd/simd_mode.hpp"

namespace buoy {

struct FluidParams {
    KernelConstants kernel;
    KernelPair kernel_pair = KernelPair::Cubic;
    float spacing = 0.02f;
    float rest_density = 1000.0f;
    float mass = 0.0f;
    float speed_of_sound = 20.0f;
    float viscosity = 0.0f;             // mu [Pa s]
    float artificial_viscosity = 0.0f;  // Monaghan's alpha
    // Morris & Monaghan 1997's switch (sph/viscosity_switch.hpp): alpha per particle, carried
    // by the world, between these bounds; `switch_decay` is their l of tau = h_s / (l c).
    bool viscosity_switch = false;
    float switch_alpha_min = 0.0f, switch_alpha_max = 0.0f, switch_decay = 0.2f;
    float surface_tension = 0.0f;  // sigma [N/m]; for Akinci's model its gamma
    SurfaceTensionModel tension_model = SurfaceTensionModel::Muller2003;
    float adhesion = 0.0f;           // Akinci's beta
    float surface_threshold = 0.0f;  // Müller's [1/m]
    glm::vec3 gravity{0.0f, -9.81f, 0.0f};
    EquationOfState eos = EquationOfState::Tait;
    float tait_b = 0.0f;  // B = rho0 c^2 / gamma (Becker & Teschner 2007, eq. 7)
    float tait_gamma = 7.0f;
    float stiffness = 0.0f;  // linear EOS k
    bool no_slip = false;
    // Continuity density (sph/wcsph_stages.hpp): the force pass also gives d rho / dt.
    bool continuity = false;
    // Its diffusive term: delta h_s c0 (h_s = h / 2, the smoothing length), 0 for none, and
    // rho0 / K (K = dp/drho at rest: c^2 for Tait, the stiffness for the linear EOS) for
    // Fourtakas et al. 2019's hydrostatic part, rho0 g . x_ij / K (0 for Molteni 2009's term).
    float diffusion = 0.0f;
    float diffusion_hydrostatic = 0.0f;
    // How this world's neighbour sums run: the scalar loops or the SIMD path on one target
    // (the world's option, sph/simd/simd_mode.hpp).
    SimdChoice simd = SimdChoice::best();

    // Which surface force acts: Müller's in the force pass, or the CSF stages
    // (sph/surface_tension.hpp) after it.
    bool muller_tension() const {
        return surface_tension > 0.0f && tension_model == SurfaceTensionModel::Muller2003;
    }
    bool csf_tension() const {
        return surface_tension > 0.0f && tension_model == SurfaceTensionModel::Csf;
    }
    bool akinci_tension() const { return tension_model == SurfaceTensionModel::Akinci2013; }
};

}  // namespace buoy
