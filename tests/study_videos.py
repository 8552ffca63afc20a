"""The study's tasks, conditions and video paths for the page tests, and
tiny real clips at those paths (shared by the questionnaire, serve and
end-to-end tests)."""

import numpy as np

from incapability.diagrams.outputs.video import EncodeVideo
from incapability.diagrams.studies.questionnaire import DEFAULT_CONDITIONS

TASKS = ["lift", "push"]
CONDITIONS = list(DEFAULT_CONDITIONS)
VIDEOS = {(t, c): f"videos/{t}_{c}.mp4" for t in TASKS for c in CONDITIONS}


def WriteTinyVideos(folder, videos=VIDEOS):
    """Half-second 32 × 32 H.264 clips at the videos' paths: the page's
    questions open only once a clip has played to its end."""
    for path in set(videos.values()):
        EncodeVideo(
            (np.full((32, 32, 3), 40 * k, np.uint8) for k in range(4)),
            out=folder / path,
            fps=8,
            size=(32, 32),
        )
