#!/usr/bin/env bash
# A multi-host lab on one machine: network-namespace hosts on a bridge that lives in a namespace of
# its own, so nothing is added to the machine's own interfaces and all lab traffic stays inside the
# namespaces this script made. Needs root (ip netns), iproute2 and nftables. docs/lab.md.
#
#   scripts/lab.sh up   NAME [HOST...]        hosts (default: mins simu align monitor) on 10.77.<n>.0/24
#   scripts/lab.sh down NAME                  stop what the lab started, delete its namespaces
#   scripts/lab.sh exec NAME HOST CMD...      run CMD on HOST
#   scripts/lab.sh addr NAME HOST             HOST's address
#   scripts/lab.sh fault NAME FAULT...        block-multicast | allow-multicast | loss HOST PCT |
#                                             partition HOST SECONDS (bounded: heals by itself)
#   scripts/lab.sh counters NAME HOST         bytes/packets received on HOST's interface
#   scripts/lab.sh run NAME --out DIR [options]   the three roles across hosts, then `down`
#
# run options:
#   --discovery multicast|peers|server   (peers and server block multicast on the bridge first)
#   --reliable                           lossless profiles, flat out (--speed max); else best effort
#   --speed S         pace (default 4; with --reliable: max)    --seed N   scenario seed (default 5)
#   --loss HOST:PCT   random loss of PCT % of UDP on HOST's ingress, from the start
#   --partition HOST:AT:SECONDS          cut HOST off the bridge at AT s of the run for SECONDS
#   --restart ROLE:AT:DOWN               kill -9 ROLE (mins|simu) at AT s, start it again DOWN s later
#   --monitor         a Cyclone DDS reader on the monitor host checks the states it reads
#   --timeout S       the whole run (default 300): every process is stopped by then
# Every process it starts is stopped by `down` (also on error or Ctrl-C); the run's outputs and
# logs stay in DIR: sim/ (flight, installation, truth), align/ (align_<id>.csv, calibration),
# *.log, counters.txt, lab.env.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
TADDS=${TADDS:-$root/build/src/cli/tadds}
CYCLONE_MONITOR=${CYCLONE_MONITOR:-$root/build/tests/interop/cyclone_monitor}

die() { echo "lab: $*" >&2; exit 1; }
ns() { echo "tl-$1-$2"; }                       # namespace of host $2 in lab $1
state_dir() { echo "/run/tadds-lab/$1"; }

need() {
  [[ $(id -u) -eq 0 ]] || die "needs root (ip netns, nftables)"
  command -v ip >/dev/null || die "ip (iproute2) not installed"
  command -v nft >/dev/null || die "nft not installed (Debian package nftables; scripts/install-deps.sh)"
}

hosts_of() { cat "$(state_dir "$1")/hosts"; }

lab_up() {
  local name=$1
  shift
  local hosts=("$@")
  [[ ${#hosts[@]} -gt 0 ]] || hosts=(mins simu align monitor)
  [[ "$name" =~ ^[a-z0-9]{1,8}$ ]] || die "lab name '$name': 1-8 lowercase letters or digits"
  local sd
  sd=$(state_dir "$name")
  [[ ! -e "$sd" ]] || die "lab '$name' is up already ($sd): scripts/lab.sh down $name"
  mkdir -p "$sd"
  printf '%s\n' "${hosts[@]}" > "$sd/hosts"
  # A /24 of 10.77.0.0/16 from the name, so two labs on one machine do not share addresses.
  local n
  n=$(( $(printf '%s' "$name" | cksum | cut -d' ' -f1) % 250 + 1 ))
  echo "10.77.$n" > "$sd/subnet"
  local br
  br=$(ns "$name" br)
  ip netns add "$br"
  ip -n "$br" link add br0 type bridge
  ip -n "$br" link set br0 up
  ip -n "$br" link set lo up
  local i=1
  for h in "${hosts[@]}"; do
    [[ "$h" =~ ^[a-z0-9]{1,8}$ ]] || die "host name '$h': 1-8 lowercase letters or digits"
    local hn
    hn=$(ns "$name" "$h")
    ip netns add "$hn"
    # Both ends are created inside the lab's namespaces: the root namespace never sees them.
    ip link add eth0 netns "$hn" type veth peer name "v$i" netns "$br"
    ip -n "$br" link set "v$i" master br0 up
    ip -n "$hn" addr add "10.77.$n.$((i + 1))/24" dev eth0
    ip -n "$hn" link set eth0 up
    ip -n "$hn" link set lo up
    ip -n "$hn" route add 224.0.0.0/4 dev eth0   # SPDP multicast goes out of eth0
    echo "$h 10.77.$n.$((i + 1)) v$i" >> "$sd/addrs"
    i=$((i + 1))
  done
  ip netns exec "$br" nft add table bridge lab
  ip netns exec "$br" nft add chain bridge lab forward '{ type filter hook forward priority 0; }'
  echo "lab $name up: ${hosts[*]} on 10.77.$n.0/24 (bridge in namespace $br)"
}

lab_down() {
  local name=$1 sd
  sd=$(state_dir "$name")
  if [[ -f "$sd/pids" ]]; then
    while read -r pid; do kill -TERM "$pid" 2>/dev/null || true; done < "$sd/pids"
    sleep 1
    while read -r pid; do kill -KILL "$pid" 2>/dev/null || true; done < "$sd/pids"
  fi
  # Whatever still runs in a lab namespace (children of the roles) is stopped too.
  for n in $(ip netns list 2>/dev/null | awk '{print $1}' | grep "^tl-$name-" || true); do
    for pid in $(ip netns pids "$n" 2>/dev/null); do kill -KILL "$pid" 2>/dev/null || true; done
    ip netns del "$n" 2>/dev/null || true
  done
  rm -rf "$sd"
  echo "lab $name down"
}

addr_of() {
  awk -v h="$2" '$1 == h {print $2}' "$(state_dir "$1")/addrs"
}
port_of() {
  awk -v h="$2" '$1 == h {print $3}' "$(state_dir "$1")/addrs"
}

# Runs CMD on HOST in the background; its pid is kept for `down`. Output to LOG.
spawn() {
  local name=$1 host=$2 log=$3
  shift 3
  ip netns exec "$(ns "$name" "$host")" "$@" > "$log" 2>&1 &
  echo $! >> "$(state_dir "$name")/pids"
  echo $!
}

lab_fault() {
  local name=$1 kind=$2
  shift 2
  local br
  br=$(ns "$name" br)
  case "$kind" in
    block-multicast)
      ip netns exec "$br" nft add rule bridge lab forward ip daddr 224.0.0.0/4 counter drop ;;
    allow-multicast)
      ip netns exec "$br" nft flush chain bridge lab forward ;;
    loss)
      local host=$1 pct=$2 hn
      [[ "$pct" =~ ^[0-9]+$ && "$pct" -le 100 ]] || die "loss: percent '$pct' is not 0..100"
      hn=$(ns "$name" "$host")
      ip netns exec "$hn" nft add table inet lab 2>/dev/null || true
      ip netns exec "$hn" nft add chain inet lab input '{ type filter hook input priority 0; }'
      ip netns exec "$hn" nft add rule inet lab input iifname eth0 meta l4proto udp numgen random mod 100 \< "$pct" counter drop ;;
    partition)
      local host=$1 secs=$2 port
      [[ "$secs" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "partition: seconds '$secs' is not a number"
      port=$(port_of "$name" "$host")
      ip netns exec "$br" nft add rule bridge lab forward iifname "$port" counter drop comment \"part-$host\"
      ip netns exec "$br" nft add rule bridge lab forward oifname "$port" counter drop comment \"part-$host\"
      # Heals by itself: the rules of this partition are deleted after SECONDS.
      ( sleep "$secs"
        for h in $(ip netns exec "$br" nft -a list chain bridge lab forward | grep "part-$host" | grep -o 'handle [0-9]*' | awk '{print $2}'); do
          ip netns exec "$br" nft delete rule bridge lab forward handle "$h" || true
        done ) &
      echo $! >> "$(state_dir "$name")/pids" ;;
    *) die "unknown fault '$kind' (block-multicast, allow-multicast, loss HOST PCT, partition HOST SECONDS)" ;;
  esac
}

lab_counters() {
  ip netns exec "$(ns "$1" "$2")" cat /sys/class/net/eth0/statistics/rx_bytes /sys/class/net/eth0/statistics/rx_packets |
    paste -sd' ' | awk -v h="$2" '{print h, "rx_bytes", $1, "rx_packets", $2}'
}

lab_run() {
  local name=$1
  shift
  local out="" discovery=multicast reliable=0 speed="" seed=5 loss="" partition="" restart="" monitor=0 timeout=300
  while [[ $# -gt 0 ]]; do
    case "$1" in
      --out) out=$2; shift 2 ;;
      --discovery) discovery=$2; shift 2 ;;
      --reliable) reliable=1; shift ;;
      --speed) speed=$2; shift 2 ;;
      --seed) seed=$2; shift 2 ;;
      --loss) loss=$2; shift 2 ;;
      --partition) partition=$2; shift 2 ;;
      --restart) restart=$2; shift 2 ;;
      --monitor) monitor=1; shift ;;
      --timeout) timeout=$2; shift 2 ;;
      *) die "run: unknown option '$1'" ;;
    esac
  done
  [[ -n "$out" ]] || die "run: --out DIR is required"
  [[ -x "$TADDS" ]] || die "no tadds executable at $TADDS (build first, or set TADDS)"
  case "$discovery" in multicast|peers|server) ;; *) die "--discovery: multicast, peers or server" ;; esac
  [[ -n "$speed" ]] || { [[ $reliable -eq 1 ]] && speed=max || speed=4; }
  mkdir -p "$out"
  out=$(cd "$out" && pwd)
  lab_up "$name" mins simu align monitor
  trap 'lab_down "'"$name"'" >/dev/null 2>&1 || true' EXIT
  trap 'exit 130' INT TERM
  # The flight and the installation the aligner is given (no truth in it), and the offline inputs.
  "$TADDS" simulate --seed "$seed" --out "$out/sim" > "$out/simulate.log" 2>&1 || die "simulate failed: $out/simulate.log"
  local domain=7
  local topics=(--imu-topic lab/imu --nav-topic lab/nav --alignment-topic lab/alignment)
  local disc=()
  case "$discovery" in
    peers)
      lab_fault "$name" block-multicast
      disc=(--peers "$(addr_of "$name" mins),$(addr_of "$name" simu),$(addr_of "$name" align),$(addr_of "$name" monitor)") ;;
    server)
      lab_fault "$name" block-multicast
      spawn "$name" align "$out/discovery-server.log" fast-discovery-server -i 0 -l "$(addr_of "$name" align)" -p 11811 >/dev/null
      disc=(--discovery-server "$(addr_of "$name" align):11811") ;;
  esac
  if [[ -n "$loss" ]]; then lab_fault "$name" loss "${loss%%:*}" "${loss##*:}"; fi
  local common=(--domain "$domain" --qos-participant tadds.participant.udp "${topics[@]}" "${disc[@]}")
  local imu_w=() imu_r=() nav_w=() nav_r=() mins_wait=()
  if [[ $reliable -eq 1 ]]; then
    imu_w=(--qos-imu-writer tadds.imu.reliable.writer)
    nav_w=(--qos-nav-writer tadds.nav.lossless.writer)
    imu_r=(--reliable)
  else
    # Best effort in step: the aligner waits up to half a second of wall time for the MINS.
    mins_wait=(--mins-wait "$(awk -v s="$speed" 'BEGIN{w = s / 2; if (w < 1) w = 1; print w}')")
  fi
  local start_at
  start_at=$(awk -v t="$(date +%s.%N)" 'BEGIN{printf "%.6f", t + 4}')
  local t0
  t0=$(date +%s.%N)
  spawn "$name" align "$out/align.log" "$TADDS" align --installation "$out/sim/installation.yaml" --out-dir "$out/align" \
    --exit-when-done --no-resume "${imu_r[@]}" "${mins_wait[@]}" "${common[@]}" > "$out/align.pid"
  if [[ $monitor -eq 1 ]]; then
    [[ -x "$CYCLONE_MONITOR" ]] || die "no Cyclone DDS monitor at $CYCLONE_MONITOR (build the tests)"
    spawn "$name" monitor "$out/monitor.log" env CYCLONEDDS_URI="<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"eth0\"/></Interfaces><AllowMulticast>$([[ $discovery == multicast ]] && echo true || echo false)</AllowMulticast></General>$([[ $discovery != multicast ]] && echo "<Discovery><ParticipantIndex>auto</ParticipantIndex><Peers><Peer address=\"$(addr_of "$name" align)\"/></Peers></Discovery>")</Domain></CycloneDDS>" \
      "$CYCLONE_MONITOR" lab/alignment "$domain" "$timeout" > "$out/monitor.pid"
  fi
  local pub=(--speed "$speed" --start-at "$start_at" --wait-readers 1 --wait-timeout 60 --seed "$seed")
  spawn "$name" mins "$out/mins.log" "$TADDS" mins "${pub[@]}" "${nav_w[@]}" "${common[@]}" > "$out/mins.pid"
  spawn "$name" simu "$out/simu.log" "$TADDS" simu "${pub[@]}" "${imu_w[@]}" "${common[@]}" > "$out/simu.pid"
  {
    echo "discovery=$discovery reliable=$reliable speed=$speed seed=$seed loss=$loss partition=$partition restart=$restart"
    for h in mins simu align monitor; do echo "$h $(addr_of "$name" "$h")"; done
  } > "$out/lab.env"
  # Faults at their times (each bounded), then the wait for the aligner.
  local at_part="" at_restart=""
  [[ -z "$partition" ]] || at_part=$(echo "$partition" | cut -d: -f2)
  [[ -z "$restart" ]] || at_restart=$(echo "$restart" | cut -d: -f2)
  local done_part=0 done_restart=0 rc=0
  while :; do
    local now
    now=$(awk -v a="$(date +%s.%N)" -v b="$t0" 'BEGIN{print a - b}')
    if [[ -n "$at_part" && $done_part -eq 0 ]] && awk -v n="$now" -v a="$at_part" 'BEGIN{exit !(n >= a)}'; then
      lab_fault "$name" partition "$(echo "$partition" | cut -d: -f1)" "$(echo "$partition" | cut -d: -f3)"
      echo "lab: $(printf '%.1f' "$now") s: partition $partition" >> "$out/faults.log"
      done_part=1
    fi
    if [[ -n "$at_restart" && $done_restart -eq 0 ]] && awk -v n="$now" -v a="$at_restart" 'BEGIN{exit !(n >= a)}'; then
      local role down
      role=$(echo "$restart" | cut -d: -f1)
      down=$(echo "$restart" | cut -d: -f3)
      kill -KILL "$(cat "$out/$role.pid")" 2>/dev/null || true
      echo "lab: $(printf '%.1f' "$now") s: killed $role, restart in $down s" >> "$out/faults.log"
      sleep "$down"
      local w=()
      [[ $role == mins ]] && w=("${nav_w[@]}") || w=("${imu_w[@]}")
      spawn "$name" "$role" "$out/$role.restarted.log" "$TADDS" "$role" "${pub[@]}" --skip-past "${w[@]}" "${common[@]}" \
        > "$out/$role.pid"
      done_restart=1
    fi
    if ! kill -0 "$(cat "$out/align.pid")" 2>/dev/null; then
      wait "$(cat "$out/align.pid")" || rc=$?
      break
    fi
    if awk -v n="$now" -v t="$timeout" 'BEGIN{exit !(n >= t)}'; then
      echo "lab: the aligner did not finish within $timeout s" >&2
      rc=124
      break
    fi
    sleep 0.2
  done
  for h in mins simu align monitor; do lab_counters "$name" "$h"; done > "$out/counters.txt"
  if [[ $monitor -eq 1 ]]; then
    local mpid
    mpid=$(cat "$out/monitor.pid")
    # The monitor ends when the states stop (its reader sees the aligner leave) or at its timeout.
    for _ in $(seq 1 100); do kill -0 "$mpid" 2>/dev/null || break; sleep 0.2; done
    wait "$mpid" 2>/dev/null || { echo "lab: the Cyclone DDS monitor failed: $out/monitor.log" >&2; [[ $rc -ne 0 ]] || rc=3; }
  fi
  echo "lab: aligner exit $rc; outputs in $out"
  return $rc
}

[[ $# -ge 2 ]] || { sed -n '2,30p' "$0"; exit 2; }
cmd=$1
name=$2
shift 2
need
case "$cmd" in
  up) lab_up "$name" "$@" ;;
  down) lab_down "$name" ;;
  exec) host=$1; shift; ip netns exec "$(ns "$name" "$host")" "$@" ;;
  addr) addr_of "$name" "$1" ;;
  fault) lab_fault "$name" "$@" ;;
  counters) lab_counters "$name" "$1" ;;
  run) lab_run "$name" "$@" ;;
  *) die "unknown command '$cmd' (up, down, exec, addr, fault, counters, run)" ;;
esac
