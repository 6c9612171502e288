# Simulated runs and their reports: the closed loop on the simulated robot, judged against the
# simulator's truth, and the files a person opens (run.json, topview.png, map.ply).
omninav_add_library(report
  SOURCES sim_run.cc run_outputs.cc run_report.cc top_view.cc evaluation.cc exploration_judge.cc
          image_overlay.cc drawing.cc
          bar_chart.cc
  DEPS omninav::navigator omninav::sim omninav::common
  PRIVATE_DEPS Threads::Threads OpenMP::OpenMP_CXX opencv_imgproc opencv_imgcodecs
               nlohmann_json::nlohmann_json)
