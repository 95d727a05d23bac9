# Fixed-point core vs an independent double-precision C++17/Eigen reference (label reference).
enable_language(CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_executable(reference_deviation reference_deviation.cpp ref_nav.cpp ref_vkf.cpp scenario.cpp)
set_target_properties(reference_deviation PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(reference_deviation PRIVATE oa_app Eigen3::Eigen)
# Eigen at -O0 dominates the run time; the reference is a tool here, not the code under test
target_compile_options(reference_deviation PRIVATE -Wall -Wextra -Werror -O2)
add_test(NAME reference.deviation COMMAND reference_deviation)
set_tests_properties(reference.deviation PROPERTIES LABELS reference TIMEOUT 120)

# The vehicle filter alone (oa_vkf) against its double reference (ref_vkf.cpp).
add_executable(vkf_deviation vkf_deviation.cpp ref_vkf.cpp scenario.cpp)
set_target_properties(vkf_deviation PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(vkf_deviation PRIVATE oa_app Eigen3::Eigen)
target_compile_options(vkf_deviation PRIVATE -Wall -Wextra -Werror -O2)
add_test(NAME reference.vkf COMMAND vkf_deviation)
set_tests_properties(reference.vkf PROPERTIES LABELS reference TIMEOUT 120 PASS_REGULAR_EXPRESSION "vkf-reference: PASS")
