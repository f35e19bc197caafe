// Unity conveniences over the pickcube C# binding (Runtime/Binding/, copied from
// bindings/csharp by bindings/tools/sync_unity.sh).
//
// Conventions: pickcube is convention-agnostic (plain math in double, the caller's units).
// Unity is left-handed, Y up, in metres; positions, rotations and matrices are passed as they
// are (no axis swap, no scale), so hits come back in Unity world space. Mirrored transforms
// (negative scale) are fine.
//
// Zero copy: Vector3 is three floats (12 bytes, sequential), so a Vector3[] or a
// NativeArray<Vector3> is passed to the library as float* with stride 12; Unity's int[]
// triangle indices are passed as uint* (same bits; a negative index is rejected by the
// library as out of range). The library copies what it keeps during the call.
using System;
using Unity.Collections;
using Unity.Collections.LowLevel.Unsafe;
using UnityEngine;
using Pickcube.Native;

namespace Pickcube
{
    public static unsafe class PickcubeUnity
    {
        public static PickcubeVec3d ToPickcube(this Vector3 v) { return new PickcubeVec3d(v.x, v.y, v.z); }

        public static Vector3 ToVector3(this PickcubeVec3d v) { return new Vector3((float)v.x, (float)v.y, (float)v.z); }

        public static PickcubeQuatd ToPickcube(this Quaternion q)
        {
            PickcubeQuatd r;
            r.x = q.x; r.y = q.y; r.z = q.z; r.w = q.w;
            return r;
        }

        /// <summary>Unity's Matrix4x4 (m[row, column]) as a column-major PickcubeTransform.</summary>
        public static PickcubeTransform ToPickcube(this Matrix4x4 m)
        {
            PickcubeTransform t;
            for (int column = 0; column < 4; column++)
                for (int row = 0; row < 4; row++)
                    t.m[4 * column + row] = m[row, column];
            return t;
        }

        /// <summary>Adds a mesh from Vector3 positions and Unity triangle indices, pinned (no copy).</summary>
        public static MeshId AddMesh(this Scene scene, Vector3[] vertices, int[] triangles)
        {
            if (vertices == null) throw new ArgumentNullException("vertices");
            fixed (Vector3* v = vertices)
            fixed (int* t = triangles)
                return scene.AddMesh((float*)v, vertices.Length, sizeof(Vector3), (uint*)t,
                                     triangles == null ? 0 : triangles.Length);
        }

        /// <summary>Adds a mesh from NativeArrays (e.g. from Mesh.AcquireReadOnlyMeshData), no copy.</summary>
        public static MeshId AddMesh(this Scene scene, NativeArray<Vector3> vertices, NativeArray<int> triangles)
        {
            return scene.AddMesh((float*)NativeArrayUnsafeUtility.GetUnsafeReadOnlyPtr(vertices), vertices.Length,
                                 sizeof(Vector3), (uint*)NativeArrayUnsafeUtility.GetUnsafeReadOnlyPtr(triangles),
                                 triangles.Length);
        }

        /// <summary>Adds a UnityEngine.Mesh (its vertices and all submeshes' triangles).</summary>
        public static MeshId AddMesh(this Scene scene, Mesh mesh)
        {
            if (mesh == null) throw new ArgumentNullException("mesh");
            return scene.AddMesh(mesh.vertices, mesh.triangles);
        }

        /// <summary>Ray pick along a Unity ray.</summary>
        public static Hit PickRay(this Cursor cursor, Scene scene, Ray ray, float maxDistance = float.PositiveInfinity)
        {
            return cursor.PickRay(scene, ray.origin.ToPickcube(), ray.direction.ToPickcube(), maxDistance);
        }

        /// <summary>Raycast along a Unity ray: the first surface it meets, no pick region.</summary>
        public static Hit Raycast(this Cursor cursor, Scene scene, Ray ray, float maxDistance = float.PositiveInfinity)
        {
            return cursor.Raycast(scene, ray.origin.ToPickcube(), ray.direction.ToPickcube(), maxDistance);
        }

        public static Color GizmoColor(EntityKind kind)
        {
            switch (kind)
            {
                case EntityKind.Vertex: return Color.red;
                case EntityKind.Edge: return Color.yellow;
                case EntityKind.Face: return Color.green;
                case EntityKind.Interior: return Color.blue;
                default: return Color.gray;
            }
        }
    }
}
