"""Worker processes that render the frames of videos, for one encoder.

VTK's software renderer (Mesa's llvmpipe) is the cost of a video: at
1280×720 one frame is most of 100 ms of CPU, against a few ms for the
annotations and the H.264 encode (``benchmarks/video_speed.py``). Its
rasterizer threads use a second core only in part, so ``RenderWorkers``
renders frames in ``workers`` processes at once: worker j renders frames
j, j + n, j + 2n, … of the video (n workers), each with its own
SceneRenderer built from the same scenario and the same plan
(``video._VideoPlan``), converts each to the encoder's pixel format
(yuv420p for H.264, as the encoder would) and puts it into one of a few
slots of shared memory; this process takes the frames in order and hands
them to the one encoder. The encoder gets the same pixels in the same order
as when this process renders them itself, so the file is the same, byte
for byte (tests).

The processes are spawned (fresh interpreters: a forked VTK/EGL context
is not safe) once per ``RenderWorkers`` and keep their renderers across
videos of the same scenario; making one costs a few seconds (imports and
the scene), so a command that renders several videos makes one.
"""

import multiprocessing
import os
import pickle
import signal
import time
import traceback
from multiprocessing import shared_memory

import numpy as np

from incapability.models import InputError

# Frames each worker may have rendered ahead of the encoder.
SLOTS = 3


def _FrameShape(size, pixel_format: str) -> tuple:
    """The array a frame travels as: planar yuv420p as PyAV's
    ``to_ndarray`` lays it out ((3h/2, w)), otherwise RGB24."""
    w, h = int(size[0]), int(size[1])
    return (h * 3 // 2, w) if pixel_format == "yuv420p" else (h, w, 3)


def _Converted(rgba: np.ndarray, pixel_format: str) -> np.ndarray:
    """An RGBA frame as ``_FrameShape`` says: converted to yuv420p by
    libswscale exactly as the encoder converts the frame it is given, or
    its RGB (the GIF encoder converts RGB24 itself)."""
    from incapability.diagrams.outputs.video import _VideoFrame

    if pixel_format == "yuv420p":
        return _VideoFrame(rgba).reformat(format="yuv420p").to_ndarray()
    return rgba[:, :, :3]


def _Worker(connection, lp_threads: int | None):
    """A worker's loop: a job is (plan arguments, pixel format, shared
    memory name, first frame, step); each frame is announced with its slot
    once written, and the slot is used again when the encoder frees it."""
    # Ctrl-C is the encoder's process's to handle (it ends the workers).
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if lp_threads is not None:
        os.environ["LP_NUM_THREADS"] = str(lp_threads)
    from incapability.diagrams.outputs.video import _VideoPlan

    renderer, scene = None, None
    while True:
        try:
            message = connection.recv()
        except EOFError:
            return
        if message[0] == "stop":
            return
        if message[0] == "prepare":
            try:
                renderer, scene = _Renderer(message[1], renderer, scene)
            except Exception:
                # Raised again, and reported, by the job that needs it.
                renderer, scene = None, None
            continue
        if message[0] != "job":
            # A "free" or "cancel" of a job that had already ended.
            continue
        _, job, pixel_format, name, first, step = message
        memory = None
        try:
            renderer, scene = _Renderer(job["scenario"], renderer, scene)
            plan = _VideoPlan(**job)
            # The encoder's process owns it and unlinks it (a spawned
            # process shares its resource tracker).
            memory = shared_memory.SharedMemory(name=name)
            shape = _FrameShape(plan.size, pixel_format)
            slots = np.ndarray((SLOTS, *shape), np.uint8, memory.buf)
            free = list(range(SLOTS))
            start = time.process_time()
            for i in range(first, len(plan), step):
                while not free:
                    reply = connection.recv()
                    if reply[0] != "free":
                        raise _Cancelled
                    free.append(reply[1])
                slot = free.pop(0)
                slots[slot] = _Converted(plan.Frame(renderer, i), pixel_format)
                connection.send(("frame", i, slot))
            connection.send(("done", time.process_time() - start))
        except _Cancelled:
            connection.send(("done", None))
        except Exception as e:
            connection.send(("error", _Picklable(e), traceback.format_exc()))
        finally:
            if memory is not None:
                slots = None
                memory.close()


def _Renderer(scenario, renderer, scene: bytes | None):
    """A SceneRenderer of ``scenario``: ``renderer`` if it is of that
    scenario (``scene``, its pickle), a new one otherwise."""
    from incapability.diagrams.outputs.video import SceneRenderer

    wanted = pickle.dumps(scenario)
    if renderer is None or scene != wanted:
        renderer = SceneRenderer(scenario=scenario)
    return renderer, wanted


class _Cancelled(Exception):
    """The encoder stopped taking frames of this job."""


def _Picklable(e: Exception) -> Exception | None:
    try:
        pickle.loads(pickle.dumps(e))
        return e
    except Exception:
        return None


class WorkerError(RuntimeError):
    """A render worker failed in a way that is no input error (its
    traceback is in the message)."""


class RenderWorkers:
    """``workers`` processes that render video frames (module doc). Use as
    a context manager, or ``Close()`` it.

    Args:
        workers: the number of processes (≥ 1).
        lp_threads: llvmpipe's rasterizer threads per worker
            (``LP_NUM_THREADS``); None: Mesa's default (one per core).
    """

    def __init__(self, *, workers: int, lp_threads: int | None = None):
        if isinstance(workers, bool) or not isinstance(workers, int):
            raise InputError(f"workers: expected an integer, got {workers!r}")
        if workers < 1:
            raise InputError(f"workers: expected at least 1, got {workers}")
        if lp_threads is not None and (
            isinstance(lp_threads, bool)
            or not isinstance(lp_threads, int)
            or lp_threads < 1
        ):
            raise InputError(
                f"lp_threads: expected an integer ≥ 1 or None, got "
                f"{lp_threads!r}"
            )
        self.workers = workers
        # The CPU time (s, all threads) the workers spent on the last video.
        self.cpu_seconds = None
        context = multiprocessing.get_context("spawn")
        self._connections, self._processes = [], []
        try:
            for _ in range(workers):
                ours, theirs = context.Pipe()
                process = context.Process(
                    target=_Worker, args=(theirs, lp_threads), daemon=True
                )
                process.start()
                theirs.close()
                self._connections.append(ours)
                self._processes.append(process)
        except BaseException:
            self.Close(terminate=True)
            raise

    def __enter__(self):
        return self

    def __exit__(self, kind, value, trace):
        self.Close(terminate=kind is not None)

    def Close(self, *, terminate: bool = False):
        """Stops the processes (at once with ``terminate``)."""
        for connection, process in zip(
            self._connections, self._processes, strict=True
        ):
            if process.is_alive() and not terminate:
                try:
                    connection.send(("stop",))
                except OSError:
                    pass
            if terminate:
                process.terminate()
            process.join(timeout=10)
            if process.is_alive():
                process.kill()
                process.join()
            connection.close()
        self._connections, self._processes = [], []

    def Prepare(self, scenario):
        """Has each worker build its renderer of ``scenario`` now (e.g.
        while this process simulates the run), not at the first video."""
        if not self._processes:
            raise InputError("these render workers are closed")
        for j in range(self.workers):
            self._Send(j, ("prepare", scenario))

    def Frames(self, job: dict, *, pixel_format: str):
        """Yields the frames of the video ``job`` (``video._VideoPlan``'s
        arguments) in order, as PyAV frames in ``pixel_format`` ("yuv420p")
        or RGB24 arrays (anything else), each the caller's own (copied out
        of the shared memory). A worker's error is raised here; if the
        caller stops early the workers' jobs are cancelled."""
        import av

        from incapability.diagrams.outputs.video import _VideoPlan

        if not self._processes:
            raise InputError("these render workers are closed")
        count = len(_VideoPlan(**job))
        shape = _FrameShape(job["size"], pixel_format)
        n = self.workers
        memories, slots, busy = [], [], set()
        try:
            for j in range(n):
                memory = shared_memory.SharedMemory(
                    create=True, size=SLOTS * int(np.prod(shape))
                )
                memories.append(memory)
                slots.append(np.ndarray((SLOTS, *shape), np.uint8, memory.buf))
                self._Send(j, ("job", job, pixel_format, memory.name, j, n))
                busy.add(j)
            for i in range(count):
                j = i % n
                message = self._Receive(j, busy)
                if message[:2] != ("frame", i):
                    raise WorkerError(f"worker {j}: unexpected {message[:2]}")
                slot = message[2]
                if pixel_format == "yuv420p":
                    yield av.VideoFrame.from_ndarray(
                        slots[j][slot], format="yuv420p"
                    )
                else:
                    # A copy: no view of the shared memory leaves here.
                    yield np.array(slots[j][slot])
                self._Send(j, ("free", slot))
            self.cpu_seconds = 0.0
            for j in range(n):
                self.cpu_seconds += self._Receive(j, busy)[1]
        finally:
            self._Cancel(busy)
            slots = None
            for memory in memories:
                memory.close()
                memory.unlink()

    def _Cancel(self, busy: set):
        """Ends the jobs of the ``busy`` workers: each is told to stop and
        read until its job has ended (a worker that cannot be is ended
        itself, and so are the others)."""
        try:
            for j in busy:
                self._Send(j, ("cancel",))
            for j in list(busy):
                while j in busy:
                    self._Receive(j, busy, raise_errors=False)
        except WorkerError:
            self.Close(terminate=True)

    def _Send(self, j: int, message):
        try:
            self._connections[j].send(message)
        except OSError as e:
            raise WorkerError(
                f"render worker {j} ended unexpectedly: {e}"
            ) from None

    def _Receive(self, j: int, busy: set, *, raise_errors: bool = True):
        """The next message of worker j (taken out of ``busy`` when its job
        has ended); its error raised (an input error as itself)."""
        try:
            message = self._connections[j].recv()
        except (EOFError, OSError):
            busy.discard(j)
            raise WorkerError(f"render worker {j} ended unexpectedly") from None
        if message[0] in ("done", "error"):
            busy.discard(j)
        if message[0] == "error" and raise_errors:
            _, error, text = message
            if isinstance(error, InputError):
                raise error
            raise WorkerError(f"render worker {j} failed:\n{text}")
        return message
