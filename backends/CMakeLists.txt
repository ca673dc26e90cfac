add_subdirectory(fcl)
add_subdirectory(ccd)
add_subdirectory(simbody)
