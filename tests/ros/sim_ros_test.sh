#!/usr/bin/env bash
# The whole ROS robot in simulation (scripts/ros-sim.sh: a private rosmaster, omninav_sim_ros,
# omninav_ros), checked from its run.json and its processes.
#   sim_ros_test.sh goal WORLD     the robot reaches the world's goal, no collision, no wrong leg
#   sim_ros_test.sh camera_dies    the camera stops mid-leg: the robot stops within 1 s, says why
#   sim_ros_test.sh launch_files   roslaunch finds the package, its launch files and both nodes
set -euo pipefail
repo=$(cd "$(dirname "$0")/../.." && pwd)
mode=$1
out=$(mktemp -d "${TMPDIR:-/tmp}/omninav-ros-test.XXXXXX")
trap 'rm -rf "$out"' EXIT
export OMNINAV_BUILD_DIR=${OMNINAV_BUILD_DIR:?the build directory}

fail() { echo "FAIL: $*" >&2; cat "$out"/ros-logs/*.log >&2 2>/dev/null | tail -n 40; exit 1; }
field() { /usr/bin/python3 -c "import json,sys; d=json.load(open('$out/run.json')); print(eval(sys.argv[1]))" "$1"; }

status=0
case "$mode" in
  goal)
    world=$2
    "$repo/scripts/ros-sim.sh" --no-build --world "$world" --seed 0 --out "$out" --speedup 3 \
      --time-limit 600 || status=$?
    [[ -f "$out/run.json" ]] || fail "no run.json"
    [[ $(field 'd["success"]') == True ]] || fail "$world: goal not reached ($(field 'd["ros"]["end"]'))"
    [[ $(field 'd["collision"]') == False ]] || fail "$world: collision"
    [[ $(field 'd["wrong_trusted_legs"]') == 0 ]] || fail "$world: a trusted leg was wrong"
    [[ $status == 0 ]] || fail "$world: exit status $status for a successful run"
    echo "$world: $(field 'd["stops"]') stops, path $(field 'round(d["path_length_m"], 2)') m, $(field 'round(d["ros"]["simulation_time_s"])') s simulated in $(field 'round(d["wall_time_s"])') s"
    ;;
  camera_dies)
    # Real time (speedup 1): the safety timeouts count on the wall clock too.
    "$repo/scripts/ros-sim.sh" --no-build --world corridor_20m --seed 0 --out "$out" --speedup 1 \
      --time-limit 60 --camera-off-after 8 || status=$?
    [[ -f "$out/run.json" ]] || fail "no run.json"
    [[ $status == 1 ]] || fail "exit status $status (expected 1: goal not reached)"
    off=$(field 'd["ros"]["camera_off_at_s"]')
    [[ $off != None ]] || fail "the camera never went off"
    late=$(field 'd["ros"]["last_motion_command_s"] - d["ros"]["camera_off_at_s"]')
    /usr/bin/python3 -c "import sys; sys.exit(0 if $late <= 1.0 else 1)" ||
      fail "the robot was still commanded to move $late s after the camera stopped"
    why=$(field 'd["ros"]["navigator_status"]')
    [[ $why == "stopped: no image on camera/image"* ]] || fail "the navigator said '$why'"
    echo "camera off at $off s (moving); last motion command $late s later; navigator: $why"
    ;;
  launch_files)
    source "$OMNINAV_BUILD_DIR/ros/setup.bash"
    mkdir -p "$out/ros-logs" && : >"$out/ros-logs/pids"
    export ROS_HOME="$out/ros-logs"
    for node in omninav_ros omninav_sim; do
      args=$(roslaunch --args "$node" omninav sim_robot.launch world:=corner 2>&1) ||
        fail "sim_robot.launch: $args"
      [[ $args == *"$OMNINAV_BUILD_DIR/ros/omninav/"* ]] || fail "sim_robot.launch, $node: $args"
    done
    args=$(roslaunch --args omninav_ros omninav omninav_ros.launch calib:=mine.yaml 2>&1) ||
      fail "omninav_ros.launch: $args"
    [[ $args == *omninav_ros* ]] || fail "omninav_ros.launch: $args"
    params=$(roslaunch --dump-params omninav omninav_ros.launch calib:=mine.yaml 2>&1)
    [[ $params == *"/omninav_ros/calib: mine.yaml"* ]] || fail "omninav_ros.launch params: $params"
    echo "both launch files resolve: $args"
    ;;
  *) echo "usage: $0 goal WORLD | camera_dies | launch_files" >&2; exit 2 ;;
esac
# No process of the run outlives it.
for pid in $(cat "$out/ros-logs/pids"); do
  if kill -0 "$pid" 2>/dev/null; then fail "process $pid of the run is still alive"; fi
done
