"""The coalescing worker on its own, without viser: bursts coalesce, the last request is
always served, errors do not stop it, and the rest-time work waits for quiet."""

from __future__ import annotations

import threading
import time

from explorer.tab.worker import Action, Request, Worker


def test_a_burst_from_many_threads_coalesces_and_the_last_value_is_served():
    state = {"value": 0}
    seen: list[int] = []

    def serve(_action):
        time.sleep(0.002)  # a computation takes a while; requests pile up meanwhile
        seen.append(state["value"])

    w = Worker(serve)
    lock = threading.Lock()

    def hammer(values):
        for v in values:
            with lock:
                state["value"] = v
            w.request()

    threads = [threading.Thread(target=hammer, args=(range(i, 400, 8),)) for i in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert w.wait_idle()
    assert seen[-1] == state["value"]  # the final value, whoever wrote it last
    assert len(seen) < 200  # 400 requests, far fewer computations
    w.close()


def test_the_newest_action_wins_with_its_data_and_errors_keep_it_running():
    actions: list[Action | None] = []
    steps: list[int | None] = []
    errors: list[BaseException] = []
    gate = threading.Event()

    def serve(request):
        if request.action is Action.EXPORT:
            raise RuntimeError("boom")
        gate.wait(5)
        actions.append(request.action)
        steps.append(request.step)

    w = Worker(serve, on_error=errors.append)
    w.request(Action.PLAY)  # blocks in serve until the gate opens
    time.sleep(0.05)
    w.request(Action.TORQUE)
    w.request(Request(Action.STEP, step=-1))
    w.request()  # a plain update after it keeps the action and its data
    assert w.busy()  # a newer request waits: an animation would stop for it
    gate.set()
    assert w.wait_idle()
    assert actions == [Action.PLAY, Action.STEP]
    assert steps == [None, -1]
    w.request(Action.EXPORT)
    assert w.wait_idle()
    assert len(errors) == 1 and "boom" in str(errors[0])
    w.request()
    assert w.wait_idle() and actions[-1] is None


def test_the_rest_work_waits_for_quiet():
    idle_runs: list[int] = []
    served = {"n": 0}

    def serve(_request):
        served["n"] += 1
        return True  # work for idle

    w = Worker(serve, idle=lambda: idle_runs.append(served["n"]), rest=0.2)
    for _ in range(5):  # requests 50 ms apart: never quiet for 0.2 s
        w.request()
        time.sleep(0.05)
    assert w.wait_idle()
    assert idle_runs == [served["n"]]  # once, after the last one
    w.close()


def test_walk_through_moves_add_up_and_end_wins():
    assert Request(Action.STEP, step=1).after(Request(Action.STEP, step=1)).step == 2
    assert Request(Action.STEP, step=None).after(Request(Action.STEP, step=1)).step is None
    assert Request().after(Request(Action.STEP, step=-1)) == Request(Action.STEP, step=-1)
    assert Request(Action.PLAY).after(Request(Action.STEP, step=1)).action is Action.PLAY
