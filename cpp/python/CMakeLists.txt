# The Python extension tetcast._core (nanobind), built against tetcast_core. Configured by
# scikit-build-core from the repository's pyproject.toml (`pip install .`), which turns the tests
# and the command-line tools off: the package build compiles the library and this module only.
find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT COMMAND_ERROR_IS_FATAL ANY)
find_package(nanobind CONFIG REQUIRED)

file(GLOB TETCAST_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# NOMINSIZE: nanobind would compile the binding with -Os; the renderers are in tetcast_core,
# compiled as for the CLI, so only the glue is affected either way.
nanobind_add_module(_core NB_STATIC NOMINSIZE ${TETCAST_PYTHON_SOURCES})
target_link_libraries(_core PRIVATE tetcast_core)

install(TARGETS _core LIBRARY DESTINATION tetcast)
# The scene files, so that scenes by name ("blunt", "default") and `extends:` work from any
# directory once the package is installed.
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../../configs/scenes/ DESTINATION tetcast/scenes
        FILES_MATCHING PATTERN "*.yaml")
