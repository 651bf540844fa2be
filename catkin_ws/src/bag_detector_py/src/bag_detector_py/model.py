"""Tiny-YOLOv3-style network (two detection scales) in PyTorch.

Layout follows keras-yolo3's ``tiny_yolo_body``: a stack of 3x3 conv + BN + LeakyReLU
blocks with 2x2 max-pooling, a coarse head at stride 32, and a fine head at stride 16
that concatenates the up-sampled coarse features with the stride-16 backbone map.
The channel widths are a parameter: the default is a quarter of darknet's tiny-YOLOv3
(16..1024 -> 8..256 with the first two kept at 8/16) so that it runs in a few tens of
milliseconds on one CPU core; the scene has one object class on a plain table, which
does not need tiny-YOLOv3's 8.8 M parameters.
"""
import torch
import torch.nn as nn

# Channels of tiny-YOLOv3 (darknet yolov3-tiny.cfg), before the width multiplier.
TINY_CHANNELS = (16, 32, 64, 128, 256, 512, 1024)


def conv_bn(cin, cout, k):
    return nn.Sequential(
        nn.Conv2d(cin, cout, k, 1, k // 2, bias=False),
        nn.BatchNorm2d(cout, momentum=0.1, eps=1e-4),
        nn.LeakyReLU(0.1, inplace=True))


def scaled_channels(width):
    return tuple(max(8, int(round(c * width))) for c in TINY_CHANNELS)


class TinyYolo(nn.Module):
    """Two-scale YOLOv3-tiny body.

    forward(x) returns [out32, out16], each of shape (B, A*(5+C), H/s, W/s), the raw
    head outputs in keras-yolo3 order (coarse scale first, using the large anchors).
    """

    strides = (32, 16)

    def __init__(self, num_classes, anchors_per_scale=3, width=0.25):
        super().__init__()
        c = scaled_channels(width)
        self.num_classes = num_classes
        self.anchors_per_scale = anchors_per_scale
        self.width = width
        no = anchors_per_scale * (5 + num_classes)
        pool = nn.MaxPool2d(2, 2)
        # stride-16 feature map x1
        self.stage1 = nn.Sequential(
            conv_bn(3, c[0], 3), pool,
            conv_bn(c[0], c[1], 3), pool,
            conv_bn(c[1], c[2], 3), pool,
            conv_bn(c[2], c[3], 3), pool,
            conv_bn(c[3], c[4], 3))
        # stride-32 feature map x2
        self.stage2 = nn.Sequential(
            pool,
            conv_bn(c[4], c[5], 3),
            conv_bn(c[5], c[6], 3),
            conv_bn(c[6], c[4], 1))
        self.head32 = nn.Sequential(conv_bn(c[4], c[5], 3), nn.Conv2d(c[5], no, 1))
        self.lateral = nn.Sequential(conv_bn(c[4], c[3], 1), nn.Upsample(scale_factor=2, mode="nearest"))
        self.head16 = nn.Sequential(conv_bn(c[3] + c[4], c[4], 3), nn.Conv2d(c[4], no, 1))
        self._init_bias()

    def _init_bias(self):
        # Objectness prior ~1 %, as is usual for YOLO heads: stabilises early training.
        for head in (self.head32, self.head16):
            conv = head[-1]
            b = conv.bias.detach().view(self.anchors_per_scale, -1)
            b.zero_()
            b[:, 4] = -4.6
            conv.bias = nn.Parameter(b.view(-1))

    def forward(self, x):
        x1 = self.stage1(x)
        x2 = self.stage2(x1)
        y1 = self.head32(x2)
        y2 = self.head16(torch.cat([self.lateral(x2), x1], 1))
        return [y1, y2]


def count_parameters(model):
    return sum(p.numel() for p in model.parameters())


@torch.no_grad()
def fuse_conv_bn(model):
    """Fold every BatchNorm into the preceding conv (inference only; exact up to float
    rounding). Returns the model, modified in place."""
    for seq in model.modules():
        if not isinstance(seq, nn.Sequential) or len(seq) < 2:
            continue
        if isinstance(seq[0], nn.Conv2d) and isinstance(seq[1], nn.BatchNorm2d):
            conv, bn = seq[0], seq[1]
            fused = nn.Conv2d(conv.in_channels, conv.out_channels, conv.kernel_size, conv.stride,
                              conv.padding, bias=True).to(conv.weight.device)
            scale = bn.weight / torch.sqrt(bn.running_var + bn.eps)
            fused.weight.copy_(conv.weight * scale.view(-1, 1, 1, 1))
            b = conv.bias if conv.bias is not None else torch.zeros_like(bn.running_mean)
            fused.bias.copy_((b - bn.running_mean) * scale + bn.bias)
            seq[0] = fused
            seq[1] = nn.Identity()
    return model
