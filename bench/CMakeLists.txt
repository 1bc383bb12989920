# The paper's experiment (Table III, Figs. 4-6): a library shared by the program and its test.
add_library(cyclik_paper_experiment STATIC paper/experiment.cpp)
target_include_directories(cyclik_paper_experiment PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/paper)
target_link_libraries(cyclik_paper_experiment PUBLIC cyclik::kinematics PRIVATE cyclik_warnings)
find_package(Threads REQUIRED)
target_link_libraries(cyclik_paper_experiment PUBLIC Threads::Threads)

add_executable(paper_experiment paper/paper_experiment.cpp)
target_link_libraries(paper_experiment PRIVATE cyclik_paper_experiment cyclik::urdf cyclik_warnings)
target_compile_definitions(paper_experiment PRIVATE CYCLIK_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
