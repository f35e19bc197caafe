// Minimal stand-ins for the UnityEngine / Unity.Collections types the pickcube Unity package
// uses, so its Runtime/ code compiles with Mono's mcs (and runs, in PickerRunner.cs) without
// Unity. Layouts that matter for interop are the real ones (Vector3: three sequential
// floats); behaviour is only what the package needs. This is NOT Unity: it proves that the
// code compiles against these signatures and that the picking logic works, nothing about the
// editor, IL2CPP or a player build.
using System;
using System.Collections.Generic;
using System.Runtime.InteropServices;

namespace UnityEngine
{
    [StructLayout(LayoutKind.Sequential)]
    public struct Vector3
    {
        public float x, y, z;
        public Vector3(float x, float y, float z) { this.x = x; this.y = y; this.z = z; }
        public static Vector3 zero { get { return new Vector3(0, 0, 0); } }
        public static Vector3 one { get { return new Vector3(1, 1, 1); } }
        public static Vector3 operator *(Vector3 a, float s) { return new Vector3(a.x * s, a.y * s, a.z * s); }
        public static Vector3 operator +(Vector3 a, Vector3 b) { return new Vector3(a.x + b.x, a.y + b.y, a.z + b.z); }
        public override string ToString() { return "(" + x + ", " + y + ", " + z + ")"; }
    }

    [StructLayout(LayoutKind.Sequential)]
    public struct Quaternion
    {
        public float x, y, z, w;
        public Quaternion(float x, float y, float z, float w) { this.x = x; this.y = y; this.z = z; this.w = w; }
        public static Quaternion identity { get { return new Quaternion(0, 0, 0, 1); } }
        public static float Angle(Quaternion a, Quaternion b)
        {
            float dot = Math.Min(Math.Abs(a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w), 1f);
            return (float)(Math.Acos(dot) * 2.0 * 180.0 / Math.PI);
        }
    }

    public struct Matrix4x4
    {
        float[] e; // column-major, as Unity's memory layout
        float[] E { get { if (e == null) { e = new float[16]; e[0] = e[5] = e[10] = e[15] = 1; } return e; } }
        public float this[int row, int column]
        {
            get { return E[4 * column + row]; }
            set { E[4 * column + row] = value; }
        }
        public static Matrix4x4 identity { get { return new Matrix4x4(); } }
        public static Matrix4x4 TRS(Vector3 t, Quaternion q, Vector3 s)
        {
            var m = new Matrix4x4();
            float x = q.x, y = q.y, z = q.z, w = q.w;
            float[,] r = {
                { 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w) },
                { 2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w) },
                { 2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y) } };
            float[] sc = { s.x, s.y, s.z };
            for (int row = 0; row < 3; row++)
                for (int c = 0; c < 3; c++)
                    m[row, c] = r[row, c] * sc[c];
            m[0, 3] = t.x; m[1, 3] = t.y; m[2, 3] = t.z;
            return m;
        }
    }

    public struct Color
    {
        public float r, g, b, a;
        public Color(float r, float g, float b, float a = 1) { this.r = r; this.g = g; this.b = b; this.a = a; }
        public static Color red { get { return new Color(1, 0, 0); } }
        public static Color yellow { get { return new Color(1, 0.92f, 0.016f); } }
        public static Color green { get { return new Color(0, 1, 0); } }
        public static Color blue { get { return new Color(0, 0, 1); } }
        public static Color gray { get { return new Color(0.5f, 0.5f, 0.5f); } }
        public static Color white { get { return new Color(1, 1, 1); } }
        public static Color magenta { get { return new Color(1, 0, 1); } }
    }

    public struct Ray
    {
        public Vector3 origin, direction;
        public Ray(Vector3 origin, Vector3 direction) { this.origin = origin; this.direction = direction; }
    }

    public class Object
    {
        public string name = "";
    }

    public class Component : Object
    {
        public Transform transform;
    }

    public class Behaviour : Component { }

    public class MonoBehaviour : Behaviour { }

    public class Transform : Component
    {
        public Vector3 position;
        public Quaternion rotation = Quaternion.identity;
        public Vector3 localScale = Vector3.one;
        public bool hasChanged = true;
        public Transform() { transform = this; }
        public Matrix4x4 localToWorldMatrix { get { return Matrix4x4.TRS(position, rotation, localScale); } }
    }

    public class Mesh : Object
    {
        public Vector3[] vertices = new Vector3[0];
        public int[] triangles = new int[0];
    }

    public class MeshFilter : Component
    {
        public Mesh sharedMesh;
    }

    public static class Gizmos
    {
        public static Color color;
        public static Matrix4x4 matrix;
        public static int Calls;
        public static void DrawWireCube(Vector3 center, Vector3 size) { Calls++; }
        public static void DrawSphere(Vector3 center, float radius) { Calls++; }
        public static void DrawWireSphere(Vector3 center, float radius) { Calls++; }
        public static void DrawLine(Vector3 from, Vector3 to) { Calls++; }
        public static void DrawRay(Vector3 from, Vector3 direction) { Calls++; }
    }

    public static class Debug
    {
        public static readonly List<string> Logged = new List<string>();
        public static void Log(object message) { Logged.Add(message.ToString()); Console.WriteLine("[Debug.Log] " + message); }
    }
}

namespace Unity.Collections
{
    public struct NativeArray<T> where T : struct
    {
        internal T[] data;
        internal GCHandle pin;
        public NativeArray(T[] source) { data = source; pin = GCHandle.Alloc(source, GCHandleType.Pinned); }
        public int Length { get { return data == null ? 0 : data.Length; } }
        public void Dispose() { if (pin.IsAllocated) pin.Free(); }
    }
}

namespace Unity.Collections.LowLevel.Unsafe
{
    public static unsafe class NativeArrayUnsafeUtility
    {
        public static void* GetUnsafeReadOnlyPtr<T>(NativeArray<T> array) where T : struct
        {
            return array.data == null || array.data.Length == 0 ? null : (void*)array.pin.AddrOfPinnedObject();
        }
    }
}

namespace UnityEngine
{
    // Unity has its own Cursor (the mouse cursor): code that imports both namespaces must
    // name Pickcube.Cursor explicitly; the stub makes the package's code prove it does.
    public static class Cursor
    {
        public static bool visible = true;
    }
}
