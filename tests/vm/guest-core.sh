# guest-core.sh - the VM tests that need the firmware core (oneaxis replay/run through
# oa_app); sourced by guest-tests.sh when the host staged /data/sim.log.

# oneaxis replay --can vcan0: the replay's frames on a real socket, and its own --candump
# record of what it sent, to compare on the host.
replay_can() {
    candump -L -r 8000000 vcan0 > /tmp/replay_cap.log &
    dump=$!
    wait_socket $dump
    oneaxis replay /data/sim.log --quiet --json --can vcan0 --candump /tmp/replay_exp.log \
        > /tmp/replay.json 2> /tmp/replay.err
    rc=$?
    sleep 0.5
    kill $dump; wait $dump 2>/dev/null
    cat /tmp/replay.json
    echo "--- stderr"; cat /tmp/replay.err
    echo "--- expected"; cat /tmp/replay_exp.log
    echo "--- candump"; cat /tmp/replay_cap.log
    return $rc
}

# --realtime: paced to the log's time stamps.
replay_realtime() {
    candump -L -r 8000000 vcan0 > /tmp/rt_cap.log &
    dump=$!
    wait_socket $dump
    echo "start uptime=$(cut -d' ' -f1 /proc/uptime)"
    oneaxis replay /data/sim3.log --quiet --json --can vcan0 --realtime --candump /tmp/rt_exp.log \
        > /tmp/rt.json 2> /tmp/rt.err
    rc=$?
    echo "end uptime=$(cut -d' ' -f1 /proc/uptime)"
    sleep 0.3
    kill $dump; wait $dump 2>/dev/null
    cat /tmp/rt.err
    echo "--- expected"; cat /tmp/rt_exp.log
    echo "--- candump"; cat /tmp/rt_cap.log
    return $rc
}

# oneaxis run live: IIO from a file tree, the GPS over a socat pty pair, PPS and LED on
# gpio-sim, CAN on vcan0. Mid-run (third epoch) the pty vanishes for a second and comes back.
start_socat() {
    socat pty,raw,echo=0,link=/tmp/gps pty,raw,echo=0,link=/tmp/gpsfeed 2>/tmp/socat.err &
    SOCAT=$!
    i=0; while [ ! -e /tmp/gpsfeed ] && [ $i -lt 50 ]; do sleep 0.1; i=$((i+1)); done
    # Held open: a pty whose slave side closes hangs up, and socat would exit.
    exec 3> /tmp/gpsfeed
}

run_live() {
    gpio_paths
    iio=/tmp/iio/iio:device0
    mkdir -p $iio
    echo 2048 > $iio/in_voltage0_raw
    echo 1.220703125 > $iio/in_voltage_scale
    start_socat
    echo pull-down > $SIM/sim_gpio3/pull
    candump -L -r 8000000 vcan0 > /tmp/run_cap.log &
    dump=$!
    wait_socket $dump
    oneaxis run --uart /tmp/gps --baud 4800 --adc $iio/in_voltage0_raw --can vcan0 \
        --pps "$CHIP:3" --led "$CHIP:5" --record /tmp/run.rec --nmea-out /tmp/run.nmea --seconds 60 \
        2> /tmp/run.err &
    run=$!
    sleep 1
    epoch=0; pulses=0
    # One epoch per second: PPS edge, then that second's sentences (as a receiver sends them).
    while IFS= read -r line; do
        if [ -z "$line" ]; then
            epoch=$((epoch+1))
            [ $epoch -ge 6 ] && break
            if [ $epoch -eq 3 ]; then
                exec 3>&-
                kill $SOCAT; wait $SOCAT 2>/dev/null
                echo "pty gone at epoch $epoch"
                sleep 1
                start_socat
                echo "pty back"
            fi
            echo pull-up > $SIM/sim_gpio3/pull; pulses=$((pulses+1))
            echo "led=$(cat $SIM/sim_gpio5/value)"
            sleep 0.5
            echo pull-down > $SIM/sim_gpio3/pull
            sleep 0.5
            continue
        fi
        printf '%s\r\n' "$line" >&3
    done < /data/gps.feed
    echo "pulses=$pulses"
    # SIGTERM is how a service manager stops it: clean exit, summary printed, files closed.
    sleep 0.5
    kill -TERM $run
    wait $run; rc=$?
    sleep 0.3
    kill $dump; wait $dump 2>/dev/null
    exec 3>&-
    kill $SOCAT 2>/dev/null
    echo "--- stderr"; cat /tmp/run.err
    echo "--- nmea"; cat /tmp/run.nmea
    echo "--- record"; cat /tmp/run.rec
    echo "--- candump"; cat /tmp/run_cap.log
    return $rc
}

section replay.can replay_can
section replay.realtime replay_realtime
section run.live run_live
