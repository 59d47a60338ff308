using System;
using System.IO;
using System.IO.Compression;

namespace GeoPose.Replay
{
    /// <summary>An RGB raster with line drawing, saved as PNG by a minimal encoder (no System.Drawing on Linux).</summary>
    public sealed class Canvas
    {
        /// <summary>Width in pixels.</summary>
        public readonly int Width;
        /// <summary>Height in pixels.</summary>
        public readonly int Height;
        /// <summary>Pixels, RGB, row-major, top row first.</summary>
        public readonly byte[] Rgb;

        /// <summary>Creates a canvas filled with a colour.</summary>
        public Canvas(int width, int height, (byte r, byte g, byte b) fill)
        {
            Width = width; Height = height; Rgb = new byte[width * height * 3];
            for (int i = 0; i < width * height; i++) { Rgb[i * 3] = fill.r; Rgb[i * 3 + 1] = fill.g; Rgb[i * 3 + 2] = fill.b; }
        }

        /// <summary>Sets one pixel (ignored outside).</summary>
        public void Set(int x, int y, (byte r, byte g, byte b) c)
        {
            if ((uint)x >= (uint)Width || (uint)y >= (uint)Height) return;
            int o = (y * Width + x) * 3;
            Rgb[o] = c.r; Rgb[o + 1] = c.g; Rgb[o + 2] = c.b;
        }

        /// <summary>Filled disc.</summary>
        public void Disc(double cx, double cy, double radius, (byte r, byte g, byte b) c)
        {
            int r = (int)Math.Ceiling(radius);
            for (int dy = -r; dy <= r; dy++)
                for (int dx = -r; dx <= r; dx++)
                    if (dx * dx + dy * dy <= radius * radius) Set((int)Math.Round(cx) + dx, (int)Math.Round(cy) + dy, c);
        }

        /// <summary>A line of the given width (discs stamped along it).</summary>
        public void Line(double x0, double y0, double x1, double y1, double width, (byte r, byte g, byte b) c)
        {
            double len = Math.Sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0));
            int steps = Math.Max(1, (int)Math.Ceiling(len * 2));
            for (int i = 0; i <= steps; i++)
            {
                double t = i / (double)steps;
                Disc(x0 + (x1 - x0) * t, y0 + (y1 - y0) * t, width / 2, c);
            }
        }

        /// <summary>Filled rectangle.</summary>
        public void Rect(int x, int y, int w, int h, (byte r, byte g, byte b) c)
        {
            for (int j = y; j < y + h; j++) for (int i = x; i < x + w; i++) Set(i, j, c);
        }

        /// <summary>Writes the canvas as an 8-bit RGB PNG.</summary>
        public void SavePng(string path) => File.WriteAllBytes(path, PngEncoder.Encode(Width, Height, Rgb));
    }

    /// <summary>PNG: signature, IHDR, one zlib IDAT (filter 0 on every row), IEND; CRC-32 computed here.</summary>
    public static class PngEncoder
    {
        static readonly uint[] CrcTable = MakeTable();

        static uint[] MakeTable()
        {
            var t = new uint[256];
            for (uint n = 0; n < 256; n++)
            {
                uint c = n;
                for (int k = 0; k < 8; k++) c = (c & 1) != 0 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
                t[n] = c;
            }
            return t;
        }

        /// <summary>CRC-32 (ISO 3309, as PNG uses) of bytes.</summary>
        public static uint Crc32(ReadOnlySpan<byte> data, uint crc = 0xFFFFFFFFu)
        {
            foreach (byte b in data) crc = CrcTable[(crc ^ b) & 0xFF] ^ (crc >> 8);
            return crc;
        }

        /// <summary>Encodes RGB pixels (top row first).</summary>
        public static byte[] Encode(int width, int height, byte[] rgb)
        {
            if (rgb.Length != width * height * 3) throw new ArgumentException("rgb must hold width * height * 3 bytes");
            var raw = new byte[height * (width * 3 + 1)];
            for (int y = 0; y < height; y++)
            {
                raw[y * (width * 3 + 1)] = 0;
                Buffer.BlockCopy(rgb, y * width * 3, raw, y * (width * 3 + 1) + 1, width * 3);
            }
            byte[] idat;
            using (var ms = new MemoryStream())
            {
                using (var z = new ZLibStream(ms, CompressionLevel.Optimal, leaveOpen: true)) z.Write(raw, 0, raw.Length);
                idat = ms.ToArray();
            }
            using var png = new MemoryStream();
            png.Write(new byte[] { 0x89, 0x50, 0x4E, 0x47, 0x0D, 0x0A, 0x1A, 0x0A });
            var ihdr = new byte[13];
            BigEndian(ihdr, 0, (uint)width); BigEndian(ihdr, 4, (uint)height);
            ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;   // 8-bit, truecolour, deflate, filter 0, no interlace
            Chunk(png, "IHDR", ihdr);
            Chunk(png, "IDAT", idat);
            Chunk(png, "IEND", Array.Empty<byte>());
            return png.ToArray();
        }

        static void Chunk(Stream s, string type, byte[] data)
        {
            var len = new byte[4]; BigEndian(len, 0, (uint)data.Length); s.Write(len);
            var head = System.Text.Encoding.ASCII.GetBytes(type);
            s.Write(head); s.Write(data);
            uint crc = Crc32(data, Crc32(head)) ^ 0xFFFFFFFFu;
            var c = new byte[4]; BigEndian(c, 0, crc); s.Write(c);
        }

        static void BigEndian(byte[] b, int o, uint v) { b[o] = (byte)(v >> 24); b[o + 1] = (byte)(v >> 16); b[o + 2] = (byte)(v >> 8); b[o + 3] = (byte)v; }
    }
}
