"""A model of ViT-B/32's size and shape with random seeded weights, for torch_bench.

Run with Debian's python3 and python3-torch: `make_vit_b32.py OUTDIR` writes
OUTDIR/vit_b32.pt (TorchScript, float32, ~350 MB) and its sidecar
OUTDIR/vit_b32.json. The shape is that of CLIP's ViT-B/32 image tower
(Radford et al. 2021, Dosovitskiy et al. 2021): 224 x 224 input, 32 x 32
patches (7 x 7 + a class token), width 768, 12 pre-norm residual attention
blocks of 12 heads with an MLP of 3072 (QuickGELU), a final LayerNorm of the
class token and a 768 x 512 projection. The weights are random (nothing is
downloaded): the cost of a forward and backward pass does not depend on them.
"""
import json
import pathlib
import sys

import torch

SIZE, PATCH, WIDTH, LAYERS, HEADS, MLP, OUT = 224, 32, 768, 12, 12, 3072, 512


class QuickGELU(torch.nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x * torch.sigmoid(1.702 * x)


class Attention(torch.nn.Module):
    def __init__(self, width: int, heads: int):
        super().__init__()
        self.heads = heads
        self.scale = float((width // heads) ** -0.5)
        self.qkv = torch.nn.Linear(width, 3 * width)
        self.out = torch.nn.Linear(width, width)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        n, t, w = x.size(0), x.size(1), x.size(2)
        qkv = self.qkv(x).reshape(n, t, 3, self.heads, w // self.heads).permute(2, 0, 3, 1, 4)
        q, k, v = qkv[0], qkv[1], qkv[2]
        a = torch.softmax(torch.matmul(q, k.transpose(-2, -1)) * self.scale, dim=-1)
        return self.out(torch.matmul(a, v).transpose(1, 2).reshape(n, t, w))


class Block(torch.nn.Module):
    def __init__(self, width: int, heads: int, mlp: int):
        super().__init__()
        self.ln_1 = torch.nn.LayerNorm(width)
        self.attn = Attention(width, heads)
        self.ln_2 = torch.nn.LayerNorm(width)
        self.mlp = torch.nn.Sequential(torch.nn.Linear(width, mlp), QuickGELU(), torch.nn.Linear(mlp, width))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = x + self.attn(self.ln_1(x))
        return x + self.mlp(self.ln_2(x))


class VisionTransformer(torch.nn.Module):
    def __init__(self):
        super().__init__()
        tokens = (SIZE // PATCH) ** 2 + 1
        self.patches = torch.nn.Conv2d(3, WIDTH, PATCH, stride=PATCH, bias=False)
        self.class_token = torch.nn.Parameter(torch.randn(WIDTH) * WIDTH ** -0.5)
        self.position = torch.nn.Parameter(torch.randn(tokens, WIDTH) * WIDTH ** -0.5)
        self.ln_pre = torch.nn.LayerNorm(WIDTH)
        self.blocks = torch.nn.Sequential(*[Block(WIDTH, HEADS, MLP) for _ in range(LAYERS)])
        self.ln_post = torch.nn.LayerNorm(WIDTH)
        self.proj = torch.nn.Parameter(torch.randn(WIDTH, OUT) * WIDTH ** -0.5)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        x = self.patches(x).flatten(2).transpose(1, 2)  # n x 49 x width
        x = torch.cat([self.class_token.expand(x.size(0), 1, -1), x], dim=1) + self.position
        x = self.blocks(self.ln_pre(x))
        return torch.matmul(self.ln_post(x[:, 0]), self.proj)


def main():
    out = pathlib.Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    torch.manual_seed(32)
    model = VisionTransformer().eval()
    params = sum(p.numel() for p in model.parameters())
    torch.jit.script(model).save(str(out / "vit_b32.pt"))
    sidecar = {"format": "sfrida.model", "version": 1, "kind": "image_encoder",
               "name": f"vit-b32-shape-random ({params} parameters)",
               "input": {"width": SIZE, "height": SIZE, "mean": [0.48145466, 0.4578275, 0.40821073],
                         "std": [0.26862954, 0.26130258, 0.27577711]},
               "output_dim": OUT}
    (out / "vit_b32.json").write_text(json.dumps(sidecar, indent=2) + "\n")
    print(f"{out / 'vit_b32.pt'}: {params} parameters")


if __name__ == "__main__":
    main()
