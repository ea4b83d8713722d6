"""tests/python/video_test.py: `sbb replay RUN --episode N --video OUT.mp4|OUT.gif`
(experiments/cli/video.h) end to end, read back with ffprobe (another
client), and the errors: no encoder, a bad extension. The run file comes
from a tiny truck `sbb run` (its episodes end early at walls and edges);
the shortest logged episode of at least 10 steps is filmed (a frame is
drawn in some 50 ms)."""

import json
import os
import shutil
import subprocess
import unittest

import h5py
import numpy as np

from support import SBB, scratch, tiny_run

FFPROBE = shutil.which("ffprobe")


def probe(path):
    """(frames, width, height) of a video, counted by ffprobe."""
    out = subprocess.run([FFPROBE, "-v", "error", "-count_frames", "-select_streams", "v:0",
                          "-show_entries", "stream=nb_read_frames,width,height", "-of", "json", path],
                         capture_output=True, text=True, check=True).stdout
    s = json.loads(out)["streams"][0]
    return int(s["nb_read_frames"]), int(s["width"]), int(s["height"])


@unittest.skipUnless(shutil.which("ffmpeg") and FFPROBE, "ffmpeg is not installed (.ci/setup installs it)")
class VideoTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.holder = unittest.TestCase()
        cls.path = tiny_run(cls.holder, "experiments/truck/quick.toml")
        with h5py.File(cls.path, "r") as f:
            lengths = f["episodes/length"][()]
        long_enough = np.where(lengths >= 10, lengths, np.iinfo(np.int64).max)
        cls.episode = int(np.argmin(long_enough) if long_enough.min() < np.iinfo(np.int64).max else np.argmax(lengths))
        cls.length = int(lengths[cls.episode])
        cls.dir = os.path.dirname(cls.path)

    @classmethod
    def tearDownClass(cls):
        cls.holder.doCleanups()

    def replay(self, *extra, env=None):
        return subprocess.run([SBB, "replay", self.path, "--episode", str(self.episode), *extra],
                              capture_output=True, text=True, env=env)

    def test_mp4_and_gif_have_a_frame_per_state(self):
        for name in ("ep.mp4", "ep.gif"):
            out = os.path.join(self.dir, name)
            p = self.replay("--video", out, "--fps", "10")
            self.assertEqual(p.returncode, 0, p.stderr)
            self.assertIn("reproduced bit for bit", p.stdout)
            self.assertIn(f"wrote {out} ({self.length + 1} frames", p.stdout)
            frames, w, h = probe(out)
            self.assertEqual(frames, self.length + 1, name)
            self.assertGreater(min(w, h), 100)
            if name.endswith(".mp4"):
                self.assertEqual((w % 2, h % 2), (0, 0), "yuv420p needs even sizes")

    def test_python_gets_the_same_frames(self):
        """Run.frames(k) are the video's frames: as many, and each close to
        the decoded video's (H.264 is lossy) and further from the others."""
        import sbb_testbed as sbb
        out = os.path.join(self.dir, "same.mp4")
        p = self.replay("--video", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        frames, w, h = probe(out)
        raw = subprocess.run(["ffmpeg", "-nostdin", "-v", "error", "-i", out, "-f", "rawvideo",
                              "-pix_fmt", "rgb24", "-"], capture_output=True, check=True).stdout
        video = np.frombuffer(raw, dtype=np.uint8).reshape(frames, h, w, 3).astype(np.int16)
        run = sbb.open_run(self.path)
        mine = list(run.frames(self.episode))
        self.assertEqual(len(mine), frames)
        titles = run.frame_titles(self.episode)
        self.assertIn(f"episode {self.episode}", titles[0])
        self.assertIn(f"step {self.length} of {self.length}, end", titles[-1])
        self.assertIn("bids", titles[0])

        def diff(j, k):  # mean |video frame j - Python frame k| over the Python frame's area
            f = mine[k]
            return float(np.abs(video[j, :f.shape[0], :f.shape[1]] - f).mean())
        for j in (0, frames // 2, frames - 1):
            self.assertLess(diff(j, j), 2.0, f"frame {j}")
        self.assertLess(diff(frames - 1, frames - 1), diff(frames - 1, frames - 2))
        self.assertLess(diff(frames - 1, frames - 1), diff(frames - 1, 0))
        self.assertFalse(np.array_equal(mine[0], mine[-1]))

    def test_no_encoder(self):
        out = os.path.join(self.dir, "none.mp4")
        env = {**os.environ, "PATH": os.path.join(scratch(self), "empty")}
        env.pop("SBB_FFMPEG", None)
        p = self.replay("--video", out, env=env)
        self.assertEqual(p.returncode, 2)
        self.assertIn("no video encoder: ffmpeg was not found on PATH", p.stderr)
        self.assertFalse(os.path.exists(out))
        env["SBB_FFMPEG"] = os.path.join(scratch(self), "no-ffmpeg")
        p = self.replay("--video", out, env=env)
        self.assertEqual(p.returncode, 2)
        self.assertIn("SBB_FFMPEG=", p.stderr)

    def test_bad_arguments(self):
        p = self.replay("--video", os.path.join(self.dir, "ep.avi"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("--video: expected an .mp4 or .gif file", p.stderr)
        p = self.replay("--video", os.path.join(self.dir, "ep.gif"), "--fps", "0")
        self.assertEqual(p.returncode, 2)
        self.assertIn("--fps", p.stderr)


if __name__ == "__main__":
    unittest.main()
