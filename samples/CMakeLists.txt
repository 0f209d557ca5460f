file(GLOB MH_SAMPLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp)
foreach(src ${MH_SAMPLE_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE opencv_multihomography ${OpenCV_LIBS})
endforeach()
# perf_refine and model_test_level share their scenes with the module's perf tests,
# accuracy_table its Merton College I scenes with the accuracy tests.
foreach(name perf_refine model_test_level accuracy_table)
    target_include_directories(${name} PRIVATE ${MH_MODULE_DIR}/perf)
endforeach()
