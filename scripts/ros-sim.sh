#!/usr/bin/env bash
# The whole ROS robot in simulation, one command (docs/reference/ros.md): a private rosmaster on a free
# loopback port, the simulator node (omninav_sim_ros) and the navigator node (omninav_ros) with
# simulation time, until the run ends (goal, collision, stops used up, the navigator stopping, or
# the time limit); then everything is shut down and DIR/run.json is written like `omninav run`'s,
# with its exit status (0 success, 1 goal not reached, 2 bad input).
#
#   scripts/ros-sim.sh [--world W] [--calib C] [--seed N] [--out DIR] [--speedup X]
#                      [--time-limit S] [--camera-off-after S] [--no-build]
set -euo pipefail
cd "$(dirname "$0")/.."

world=corridor_20m calib=default seed=0 out=out/ros-run speedup=3 time_limit=900
camera_off=0 build=1
usage() { sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; }
while (($#)); do
  case "$1" in
    --world) world=$2; shift 2 ;;
    --calib) calib=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --speedup) speedup=$2; shift 2 ;;
    --time-limit) time_limit=$2; shift 2 ;;
    --camera-off-after) camera_off=$2; shift 2 ;;
    --no-build) build=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "ros-sim.sh: unknown argument '$1' (--help lists them)" >&2; exit 2 ;;
  esac
done
[[ "$seed" =~ ^[0-9]+$ ]] || { echo "ros-sim.sh: --seed: expected a non-negative integer, got '$seed'" >&2; exit 2; }

if ((build)); then ./scripts/build.sh >&2; fi
bin=${OMNINAV_BUILD_DIR:-build/release}/src
for exe in "$bin/ros_nav/omninav_ros" "$bin/sim_ros/omninav_sim_ros"; do
  [[ -x "$exe" ]] || { echo "ros-sim.sh: $exe not built (ROS 1 packages missing? scripts/deps.sh installs them)" >&2; exit 2; }
done

mkdir -p "$out"
out=$(cd "$out" && pwd)
logs="$out/ros-logs"
mkdir -p "$logs"
rm -f "$out/run.json"

# A free loopback port for the private master (the system Python: ROS's scripts use it too).
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1 ROS_HOME="$logs" ROS_LOG_DIR="$logs"
unset ROS_HOSTNAME

pids=()
cleanup() {
  # SIGINT first (the navigator stops the robot), then whatever is left.
  for pid in "${pids[@]}"; do kill -INT "$pid" 2>/dev/null || true; done
  for _ in $(seq 30); do
    alive=0
    for pid in "${pids[@]}"; do kill -0 "$pid" 2>/dev/null && alive=1; done
    ((alive)) || break
    sleep 0.1
  done
  for pid in "${pids[@]}"; do kill -KILL "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
}
trap cleanup EXIT

rosmaster --core -p "$port" >"$logs/rosmaster.log" 2>&1 &
master=$!
pids+=("$master")
for _ in $(seq 100); do
  rosparam set /use_sim_time true >/dev/null 2>&1 && break
  sleep 0.1
done
rosparam get /use_sim_time >/dev/null 2>&1 || { echo "ros-sim.sh: rosmaster did not start on port $port ($logs/rosmaster.log)" >&2; exit 3; }

"$bin/sim_ros/omninav_sim_ros" __name:=omninav_sim _world:="$world" _calib:="$calib" \
  _seed:="$seed" _speedup:="$speedup" _time_limit_s:="$time_limit" _out:="$out" \
  _camera_off_after_s:="$camera_off" >"$logs/omninav_sim.log" 2>&1 &
sim=$!
pids=("$sim" "${pids[@]}")
# The robot's radius, from the simulator's description of it.
radius=""
for _ in $(seq 100); do
  radius=$(rosparam get /omninav_sim/robot_radius_m 2>/dev/null) && break
  kill -0 "$sim" 2>/dev/null || break
  sleep 0.1
done
if [[ -z "$radius" ]]; then
  wait "$sim" && status=0 || status=$?
  tail -n 1 "$logs/omninav_sim.log" >&2
  exit "$status"
fi

"$bin/ros_nav/omninav_ros" __name:=omninav_ros _calib:="$calib" _robot_radius_m:="$radius" \
  >"$logs/omninav_ros.log" 2>&1 &
nav=$!
pids=("$nav" "${pids[@]}")
echo "${pids[*]}" >"$logs/pids"  # the processes of this run (tests check none outlives it)
echo "ros-sim.sh: $world seed $seed on $ROS_MASTER_URI, logs in $logs" >&2

wait "$sim" && status=0 || status=$?
tail -n 1 "$logs/omninav_sim.log" >&2
if [[ -f "$out/run.json" ]]; then echo "wrote $out/run.json" >&2; fi
exit "$status"
