# Consumer of an installed sectan with the CVODE component.
cmake_minimum_required(VERSION 3.21)
project(sectan_consumer_cvode LANGUAGES CXX)

find_package(sectan CONFIG REQUIRED COMPONENTS cvode)
if(NOT sectan_cvode_FOUND OR NOT TARGET sectan::cvode OR NOT TARGET SUNDIALS::cvode)
    message(FATAL_ERROR "COMPONENTS cvode did not provide sectan::cvode and SUNDIALS::cvode")
endif()
message(STATUS "sectan consumer: SUNDIALS ${SUNDIALS_VERSION} from ${SUNDIALS_DIR}")
if(SECTAN_EXPECTED_SUNDIALS_VERSION AND NOT SUNDIALS_VERSION VERSION_EQUAL SECTAN_EXPECTED_SUNDIALS_VERSION)
    message(FATAL_ERROR "COMPONENTS cvode found SUNDIALS ${SUNDIALS_VERSION} (${SUNDIALS_DIR}), "
                        "not the ${SECTAN_EXPECTED_SUNDIALS_VERSION} sectan was built with")
endif()

add_executable(cvode_consumer main.cpp)
target_link_libraries(cvode_consumer PRIVATE sectan::cvode)
enable_testing()
add_test(NAME cvode_consumer COMMAND cvode_consumer)
