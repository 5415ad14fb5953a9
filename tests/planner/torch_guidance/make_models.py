"""Makes the tiny TorchScript models the plug-in tests load (docs/plugins.md).

Run with Debian's python3 and python3-torch: `make_models.py OUTDIR`. Every
model is a small network with seeded weights, scripted and saved beside its
sidecar; nothing is downloaded. The bad models are the failures a user can
hand the planner: a corrupt archive, a wrong input or output shape, a
missing sidecar field, NaN outputs.
"""
import json
import pathlib
import sys

import torch

torch.manual_seed(17)


class TinyImageEncoder(torch.nn.Module):
    """Image (1x3xHxW) -> embedding (1xD): two convolutions, a pool, a linear map."""

    def __init__(self, dim: int, channels: int = 3):
        super().__init__()
        self.conv1 = torch.nn.Conv2d(channels, 8, 3, stride=2, padding=1)
        self.conv2 = torch.nn.Conv2d(8, 16, 3, stride=2, padding=1)
        self.head = torch.nn.Linear(16 * 4, dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = torch.tanh(self.conv1(x))
        x = torch.tanh(self.conv2(x))
        x = torch.nn.functional.adaptive_avg_pool2d(x, 2)
        return self.head(x.flatten(1))


class TinyAudioEncoder(torch.nn.Module):
    """Log-mel (1 x n_mels x frames) -> embedding (1xD)."""

    def __init__(self, n_mels: int, dim: int):
        super().__init__()
        self.conv = torch.nn.Conv1d(n_mels, 16, 5, padding=2)
        self.head = torch.nn.Linear(16, dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = torch.tanh(self.conv(x)).mean(dim=2)
        return self.head(x)


class BatchOfOneEncoder(torch.nn.Module):
    """Takes a batch of one only (returns the first row): fine without --augs, wrong with it."""

    def __init__(self, dim: int):
        super().__init__()
        self.inner = TinyImageEncoder(dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.inner(x)[0:1]


class NanEncoder(torch.nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x.mean(dim=(2, 3)) * float("nan")


def image_sidecar(kind, name, dim, size=32):
    return {"format": "sfrida.model", "version": 1, "kind": kind, "name": name,
            "input": {"width": size, "height": size, "mean": [0.48, 0.46, 0.41], "std": [0.27, 0.26, 0.28]},
            "output_dim": dim}


def save(out, stem, module, sidecar):
    torch.jit.script(module.eval()).save(str(out / f"{stem}.pt"))
    (out / f"{stem}.json").write_text(json.dumps(sidecar, indent=2) + "\n")


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    save(out, "image_encoder", TinyImageEncoder(8), image_sidecar("image_encoder", "tiny-conv", 8))
    save(out, "image_encoder_f64", TinyImageEncoder(8).double(), image_sidecar("image_encoder", "tiny-conv-f64", 8))
    save(out, "emotion", TinyImageEncoder(9), image_sidecar("emotion", "tiny-artemis", 9))
    save(out, "emotion_f64", TinyImageEncoder(9).double(), image_sidecar("emotion", "tiny-artemis-f64", 9))
    audio = {"format": "sfrida.model", "version": 1, "kind": "audio_encoder", "name": "tiny-audio",
             "input": {"sample_rate": 16000, "n_fft": 512, "hop": 160, "n_mels": 32, "frames": 100},
             "output_dim": 8}
    save(out, "audio_encoder", TinyAudioEncoder(32, 8), audio)

    # Bad models.
    save(out, "wrong_output", TinyImageEncoder(7), image_sidecar("image_encoder", "says-8-gives-7", 8))
    save(out, "wrong_input", TinyImageEncoder(8, channels=1), image_sidecar("image_encoder", "one-channel", 8))
    save(out, "nan_output", NanEncoder(), image_sidecar("image_encoder", "nan", 3))
    save(out, "batch_of_one", BatchOfOneEncoder(8), image_sidecar("image_encoder", "batch-of-one", 8))
    save(out, "emotion_not_9", TinyImageEncoder(8), image_sidecar("emotion", "eight-logits", 8))
    save(out, "missing_field", TinyImageEncoder(8),
         {k: v for k, v in image_sidecar("image_encoder", "no-output-dim", 8).items() if k != "output_dim"})
    (out / "corrupt.pt").write_bytes(b"PK\x03\x04 this is not a TorchScript archive" * 8)
    (out / "corrupt.json").write_text(json.dumps(image_sidecar("image_encoder", "corrupt", 8)) + "\n")
    save(out, "no_sidecar", TinyImageEncoder(8), {})
    (out / "no_sidecar.json").unlink()

    # Precomputed embeddings (what a Python tokeniser + text tower would write).
    g = torch.Generator().manual_seed(5)
    for stem in ("text_embedding", "audio_embedding"):
        vec = torch.randn(8, generator=g, dtype=torch.float64).tolist()
        (out / f"{stem}.json").write_text(json.dumps({"format": "sfrida.embedding", "version": 1,
                                                      "name": stem, "vector": vec}) + "\n")


if __name__ == "__main__":
    main()
