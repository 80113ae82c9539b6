# Pure core: the paper's models, observer and controller. Links Eigen alone: no DDS, logging or
# YAML header may appear here.
set(SHIPLAND_CORE_SOURCES
  src/quadrotor.cpp
  src/vessel.cpp
  src/disturbances.cpp
  src/relative_model.cpp
  src/observer.cpp
  src/controller.cpp
  src/plant.cpp
  src/checks.cpp
  src/waves.cpp
  src/deck_sensor.cpp
  src/descent.cpp
  src/deck_predictor.cpp
  src/deck_estimator.cpp
  src/rotor_lag.cpp
  src/wind.cpp
  src/contact.cpp
  src/state_io.cpp)

add_library(shipland_core ${SHIPLAND_CORE_SOURCES})
target_include_directories(shipland_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(shipland_core PUBLIC Eigen3::Eigen)
set_target_properties(shipland_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
