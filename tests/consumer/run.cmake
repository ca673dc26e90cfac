# ctest driver: install the build tree into a scratch prefix, configure and build the consumer
# project against it with find_package(sca CONFIG), run it on an installed model.
set(prefix ${SCA_BINARY_DIR}/test_scratch/consumer/prefix)
set(build ${SCA_BINARY_DIR}/test_scratch/consumer/build)
file(REMOVE_RECURSE ${SCA_BINARY_DIR}/test_scratch/consumer)
# A sanitized libsca needs the sanitizer runtime in the program too.
set(consumer_flags "")
if(SCA_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined")
endif()
foreach(step
    "${CMAKE_COMMAND};--install;${SCA_BINARY_DIR};--prefix;${prefix}"
    "${CMAKE_COMMAND};-S;${SCA_SOURCE_DIR}/tests/consumer;-B;${build};-DCMAKE_PREFIX_PATH=${prefix};-DCMAKE_BUILD_TYPE=Release;-DCMAKE_CXX_FLAGS=${consumer_flags}"
    "${CMAKE_COMMAND};--build;${build}"
    "${build}/consumer;${prefix}/share/sca/models/panda")
  execute_process(COMMAND ${step} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "step failed (${rc}): ${step}\n${out}\n${err}")
  endif()
endforeach()
message(STATUS "${out}")
# The public interface only: internal headers are not installed.
if(EXISTS ${prefix}/include/sca/cycle_frame.hpp)
  message(FATAL_ERROR "internal header cycle_frame.hpp is installed")
endif()
if(NOT out MATCHES "consumer ok 9 13")
  message(FATAL_ERROR "unexpected consumer output: ${out}")
endif()
