file(GLOB MH_SAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp)
foreach(src ${MH_SAMPLE_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE opencv_multihomography ${OpenCV_LIBS})
endforeach()
# perf_refine and model_test_level share their scenes with the module's perf tests.
target_include_directories(perf_refine PRIVATE ${MH_MODULE_DIR}/perf)
target_include_directories(model_test_level PRIVATE ${MH_MODULE_DIR}/perf)
