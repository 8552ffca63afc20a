"""Not a test module: `tests/integration/test_study_end_to_end.py`
still imports `WriteTinyVideos` from here (another session owns that file). The
questionnaire's tests are in `test_studies_questionnaire.py`, the clips in
`study_videos.py`; delete this file once that import reads `study_videos`."""

from study_videos import WriteTinyVideos

__all__ = ["WriteTinyVideos"]
