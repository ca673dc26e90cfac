# The closed-loop simulator (include/sca/simulation.hpp): C++20, no Simbody header; Simbody's
# forward dynamics is behind backends/simbody/simtk_simulator.hpp (Eigen only), compiled with the
# Simbody backend's rules (C++17, no NDEBUG). Depends on include/sca, the Simbody backend's
# internal interface and the reference field formulas (reference/controller/avoidance.hpp).
sca_add_part(sca_sim SOURCES simulation.cpp scenarios.cpp)
