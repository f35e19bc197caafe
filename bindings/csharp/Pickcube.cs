// Idiomatic C# layer over the generated declarations (Pickcube.Native.g.cs).
//
//   using (var scene = new Pickcube.Scene())
//   using (var cursor = new Pickcube.Cursor(pickDistance: 0.05))
//   {
//       MeshId mesh = scene.AddMesh(positions, triangles);        // float[] xyz, uint[]
//       ObjectId obj = scene.AddObject(mesh, Transforms.Identity, userData: 42);
//       scene.Commit();
//       Hit hit = cursor.Pick(scene, new Vec3(0.9, 0.9, 0.0));
//       if (hit.Kind != EntityKind.None) { /* hit.UserData == 42 */ }
//   }
//
// Ownership: Scene and Cursor own their native handle through a SafeHandle (released once,
// by Dispose or by the finalizer). Errors: every failed call throws PickcubeException with
// the status and the library's message (pickcube_last_error_message(), read on the calling
// thread right after the call). Mesh input is not copied on the managed side: arrays and
// spans are pinned for the duration of the call (the library copies what it keeps).
//
// IL2CPP / AOT: only blittable P/Invoke with raw pointers, no generic P/Invoke, no delegates,
// no callbacks. Compiles with C# 7.2 (mcs -langversion:7.2, Unity 2018.3+); define
// PICKCUBE_NO_SPAN to leave out the Span<T> overloads on runtimes without System.Span.
using System;
using System.Runtime.InteropServices;
using System.Text;
using Microsoft.Win32.SafeHandles;
using Pickcube.Native;

namespace Pickcube.Native
{
    public partial struct PickcubeVec3d
    {
        public PickcubeVec3d(double x, double y, double z) { this.x = x; this.y = y; this.z = z; }
        public override string ToString() { return "(" + x + ", " + y + ", " + z + ")"; }
    }
}

namespace Pickcube
{
    /// <summary>Status codes of the C interface (PICKCUBE_OK, PICKCUBE_ERROR_*).</summary>
    public enum Status
    {
        Ok = Api.PICKCUBE_OK,
        NullArgument = Api.PICKCUBE_ERROR_NULL_ARGUMENT,
        InvalidArgument = Api.PICKCUBE_ERROR_INVALID_ARGUMENT,
        InvalidHandle = Api.PICKCUBE_ERROR_INVALID_HANDLE,
        BufferTooSmall = Api.PICKCUBE_ERROR_BUFFER_TOO_SMALL,
        OutOfMemory = Api.PICKCUBE_ERROR_OUT_OF_MEMORY,
        Busy = Api.PICKCUBE_ERROR_BUSY,
        Unsupported = Api.PICKCUBE_ERROR_UNSUPPORTED,
        Internal = Api.PICKCUBE_ERROR_INTERNAL,
    }

    /// <summary>A failed pickcube call: the status and the library's message.</summary>
    public class PickcubeException : Exception
    {
        public readonly Status Status;
        /// <summary>The status name, e.g. "PICKCUBE_ERROR_INVALID_ARGUMENT".</summary>
        public readonly string StatusName;
        /// <summary>pickcube_last_error_message() right after the failed call.</summary>
        public readonly string LibraryMessage;

        public PickcubeException(Status status, string statusName, string libraryMessage)
            : base(statusName + ": " + libraryMessage)
        {
            Status = status;
            StatusName = statusName;
            LibraryMessage = libraryMessage;
        }
    }

    public enum EntityKind : uint
    {
        None = Api.PICKCUBE_ENTITY_NONE,
        Vertex = Api.PICKCUBE_ENTITY_VERTEX,
        Edge = Api.PICKCUBE_ENTITY_EDGE,
        Face = Api.PICKCUBE_ENTITY_FACE,
        Interior = Api.PICKCUBE_ENTITY_INTERIOR,
    }

    /// <summary>A mesh inside a scene (a generational id; 0 is never valid).</summary>
    public struct MeshId : IEquatable<MeshId>
    {
        public readonly ulong Value;
        public MeshId(ulong value) { Value = value; }
        public bool Equals(MeshId o) { return Value == o.Value; }
        public override bool Equals(object o) { return o is MeshId && Equals((MeshId)o); }
        public override int GetHashCode() { return Value.GetHashCode(); }
        public override string ToString() { return "MeshId(" + Value + ")"; }
        public static bool operator ==(MeshId a, MeshId b) { return a.Value == b.Value; }
        public static bool operator !=(MeshId a, MeshId b) { return a.Value != b.Value; }
    }

    /// <summary>An object inside a scene (a generational id; 0 is never valid).</summary>
    public struct ObjectId : IEquatable<ObjectId>
    {
        public readonly ulong Value;
        public ObjectId(ulong value) { Value = value; }
        public bool Equals(ObjectId o) { return Value == o.Value; }
        public override bool Equals(object o) { return o is ObjectId && Equals((ObjectId)o); }
        public override int GetHashCode() { return Value.GetHashCode(); }
        public override string ToString() { return "ObjectId(" + Value + ")"; }
        public static bool operator ==(ObjectId a, ObjectId b) { return a.Value == b.Value; }
        public static bool operator !=(ObjectId a, ObjectId b) { return a.Value != b.Value; }
    }

    /// <summary>A picked entity (PickcubeHit as plain managed values).</summary>
    public struct Hit
    {
        public EntityKind Kind;
        public uint Element;
        public ObjectId Object;
        public ulong UserData;
        public MeshId Mesh;
        /// <summary>Face/interior: the input triangle; otherwise Api.PICKCUBE_NO_INDEX.</summary>
        public uint Triangle;
        public PickcubeVec3d Point;
        public PickcubeVec3d Normal;
        public double Distance;
        public double EdgeParameter;

        public static Hit From(ref PickcubeHit h)
        {
            Hit r;
            r.Kind = (EntityKind)h.kind;
            r.Element = h.element;
            r.Object = new ObjectId(h.object_id);
            r.UserData = h.user_data;
            r.Mesh = new MeshId(h.mesh_id);
            r.Triangle = h.triangle;
            r.Point = h.point;
            r.Normal = h.normal;
            r.Distance = h.distance;
            r.EdgeParameter = h.edge_parameter;
            return r;
        }

        public override string ToString()
        {
            return Kind + " " + Element + " of " + Object + " at " + Point + " d=" + Distance;
        }
    }

    /// <summary>A snap result (PickcubeSnap, or a PickcubeSnapCandidate) as managed values.</summary>
    public struct Snap
    {
        /// <summary>One Api.PICKCUBE_SNAP_* flag, or PICKCUBE_SNAP_NONE.</summary>
        public uint Mode;
        public uint Index;
        public PickcubeVec3d Point;
        public double Distance;
        /// <summary>Api.PICKCUBE_SNAP_RULE_*.</summary>
        public uint Rule;
        /// <summary>The entities involved (0, 1 or 2).</summary>
        public Hit[] Hits;
        /// <summary>Api.PICKCUBE_SNAP_GUIDE_*.</summary>
        public uint GuideKind;
        public PickcubeVec3d GuideFrom, GuideTo, GuideCentre, GuideNormal;
        public double GuideRadius;
        /// <summary>Snap only: the cursor position used and the world tolerance.</summary>
        public PickcubeVec3d Cursor;
        public double Tolerance;
        /// <summary>Snap only: the number of candidates.</summary>
        public uint CandidateCount;
        /// <summary>Candidates only: the winner / the previous winner.</summary>
        public bool Winner, Sticky;

        public bool IsNone { get { return Mode == Api.PICKCUBE_SNAP_NONE; } }

        static Hit[] HitsOf(uint count, ref PickcubeHit h0, ref PickcubeHit h1)
        {
            var hits = new Hit[count > 2 ? 2 : count];
            if (hits.Length > 0) hits[0] = Hit.From(ref h0);
            if (hits.Length > 1) hits[1] = Hit.From(ref h1);
            return hits;
        }

        public static Snap From(ref PickcubeSnap s)
        {
            var r = new Snap();
            r.Mode = s.mode; r.Index = s.index; r.Point = s.point; r.Distance = s.distance;
            r.Rule = s.rule; r.Hits = HitsOf(s.hit_count, ref s.hits_0, ref s.hits_1);
            r.GuideKind = s.guide_kind; r.CandidateCount = s.candidate_count;
            r.GuideFrom = s.guide_from; r.GuideTo = s.guide_to; r.GuideCentre = s.guide_centre;
            r.GuideNormal = s.guide_normal; r.GuideRadius = s.guide_radius;
            r.Cursor = s.cursor; r.Tolerance = s.tolerance;
            return r;
        }

        public static Snap From(ref PickcubeSnapCandidate s)
        {
            var r = new Snap();
            r.Mode = s.mode; r.Index = s.index; r.Point = s.point; r.Distance = s.distance;
            r.Rule = s.rule; r.Hits = HitsOf(s.hit_count, ref s.hits_0, ref s.hits_1);
            r.GuideKind = s.guide_kind; r.Winner = s.winner != 0; r.Sticky = s.sticky != 0;
            r.GuideFrom = s.guide_from; r.GuideTo = s.guide_to; r.GuideCentre = s.guide_centre;
            r.GuideNormal = s.guide_normal; r.GuideRadius = s.guide_radius;
            return r;
        }
    }

    /// <summary>Column-major 4x4 affine transforms (PickcubeTransform). (Not "Transform": that would clash with UnityEngine.Transform.)</summary>
    public static class Transforms
    {
        public static PickcubeTransform Identity { get { return Api.pickcube_transform_identity(); } }

        public static unsafe PickcubeTransform Translation(double x, double y, double z)
        {
            PickcubeTransform t = Api.pickcube_transform_identity();
            t.m[12] = x; t.m[13] = y; t.m[14] = z;
            return t;
        }

        /// <summary>From 16 column-major doubles (m[4 * column + row]).</summary>
        public static unsafe PickcubeTransform FromColumnMajor(double[] m)
        {
            if (m == null || m.Length != 16) throw new ArgumentException("16 doubles expected", "m");
            PickcubeTransform t;
            for (int i = 0; i < 16; i++) t.m[i] = m[i];
            return t;
        }

        /// <summary>From 16 row-major doubles (rows[4 * row + column]).</summary>
        public static unsafe PickcubeTransform FromRowMajor(double[] rows)
        {
            if (rows == null || rows.Length != 16) throw new ArgumentException("16 doubles expected", "rows");
            fixed (double* p = rows) return Api.pickcube_transform_from_row_major(p);
        }
    }

    /// <summary>Library-wide helpers: version, status names, error messages, layout check.</summary>
    public static unsafe class Library
    {
        static bool checkedLayout;
        static string layoutError;

        public static uint Version { get { return Api.pickcube_version(); } }

        public static string StatusName(int status) { return Utf8(Api.pickcube_status_string(status)); }

        public static string LastErrorMessage { get { return Utf8(Api.pickcube_last_error_message()); } }

        internal static string Utf8(byte* s)
        {
            if (s == null) return "";
            int n = 0;
            while (s[n] != 0) n++;
            return n == 0 ? "" : Encoding.UTF8.GetString(s, n);
        }

        /// <summary>Throws PickcubeException when status is not PICKCUBE_OK. Call it right
        /// after the native call, on the same thread (the message is thread-local).</summary>
        public static void Check(int status)
        {
            if (status != Api.PICKCUBE_OK)
                throw new PickcubeException((Status)status, StatusName(status), LastErrorMessage);
        }

        /// <summary>Null when every struct of this binding has the size and field offsets the
        /// loaded library reports, and the library's major version matches; otherwise a
        /// description of the first difference.</summary>
        public static string LayoutMismatch()
        {
            uint major = Api.pickcube_version() >> 22;
            if (major != Api.PICKCUBE_VERSION_MAJOR)
                return "library major version " + major + ", binding " + Api.PICKCUBE_VERSION_MAJOR;
            foreach (var s in Layout.Structs)
            {
                ulong native = (ulong)Api.pickcube_struct_size(s.Id);
                int managed = Marshal.SizeOf(s.Type);
                if (native != (ulong)managed)
                    return s.Name + ": library size " + native + ", binding " + managed;
                uint count = Api.pickcube_struct_field_count(s.Id);
                if (count != s.Fields.Length)
                    return s.Name + ": library has " + count + " fields, binding " + s.Fields.Length;
                for (uint f = 0; f < count; f++)
                {
                    ulong off = (ulong)Api.pickcube_struct_field_offset(s.Id, f);
                    long mine = (long)Marshal.OffsetOf(s.Type, s.Fields[f]);
                    if (off != (ulong)mine)
                        return s.Name + "." + s.Fields[f] + ": library offset " + off + ", binding " + mine;
                }
            }
            return null;
        }

        /// <summary>Checks the layout once per process; throws PickcubeException(Unsupported)
        /// when the loaded library was built from a different header than this binding.</summary>
        public static void EnsureCompatible()
        {
            if (!checkedLayout)
            {
                layoutError = LayoutMismatch();
                checkedLayout = true;
            }
            if (layoutError != null)
                throw new PickcubeException(Status.Unsupported, "PICKCUBE_ERROR_UNSUPPORTED",
                    "the loaded pickcube library does not match this binding (" + layoutError +
                    "); regenerate bindings/csharp/Pickcube.Native.g.cs or ship the matching library");
        }
    }

    sealed class SceneHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        public SceneHandle() : base(true) { }
        internal void Set(IntPtr p) { SetHandle(p); }
        protected override bool ReleaseHandle() { Api.pickcube_scene_release(handle); return true; }
    }

    sealed class CursorHandle : SafeHandleZeroOrMinusOneIsInvalid
    {
        public CursorHandle() : base(true) { }
        internal void Set(IntPtr p) { SetHandle(p); }
        protected override bool ReleaseHandle() { Api.pickcube_cursor_release(handle); return true; }
    }

    /// <summary>A scene: meshes and objects. Edit from any thread; pick from many threads
    /// (each with its own Cursor) after Commit().</summary>
    public sealed unsafe class Scene : IDisposable
    {
        readonly SceneHandle handle;

        public Scene()
        {
            Library.EnsureCompatible();
            IntPtr p;
            handle = new SceneHandle();
            Library.Check(Api.pickcube_scene_create(&p));
            handle.Set(p);
        }

        public bool IsDisposed { get { return handle.IsClosed; } }
        public void Dispose() { handle.Dispose(); }

        /// <summary>The raw PickcubeScene* (valid while this Scene is alive).</summary>
        public IntPtr DangerousGetHandle() { return Live(); }

        IntPtr Live()
        {
            if (handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Pickcube.Scene");
            return handle.DangerousGetHandle();
        }

        /// <summary>A mesh description with every field at its default.</summary>
        public static PickcubeMeshDesc DefaultMeshDesc() { return Api.pickcube_mesh_desc_default(); }

        /// <summary>Adds a mesh from a raw description (pointers must stay valid during the call).</summary>
        public MeshId AddMesh(ref PickcubeMeshDesc desc)
        {
            ulong id;
            fixed (PickcubeMeshDesc* d = &desc)
                Library.Check(Api.pickcube_scene_add_mesh(Live(), d, &id));
            return new MeshId(id);
        }

        /// <summary>Adds a mesh from float positions at a byte stride (0 = packed xyz), e.g. an
        /// interleaved vertex buffer or a Vector3* (stride 12). No managed copy is made.</summary>
        public MeshId AddMesh(float* positions, int positionCount, int strideBytes,
                              uint* triangles, int triangleIndexCount)
        {
            PickcubeMeshDesc d = Api.pickcube_mesh_desc_default();
            d.positions_f32 = positions;
            d.position_count = (UIntPtr)(uint)Checked(positionCount, "positionCount");
            d.position_stride_bytes = (UIntPtr)(uint)Checked(strideBytes, "strideBytes");
            d.triangles = triangles;
            d.triangle_index_count = (UIntPtr)(uint)Checked(triangleIndexCount, "triangleIndexCount");
            return AddMesh(ref d);
        }

        /// <summary>The same with double positions.</summary>
        public MeshId AddMesh(double* positions, int positionCount, int strideBytes,
                              uint* triangles, int triangleIndexCount)
        {
            PickcubeMeshDesc d = Api.pickcube_mesh_desc_default();
            d.positions_f64 = positions;
            d.position_count = (UIntPtr)(uint)Checked(positionCount, "positionCount");
            d.position_stride_bytes = (UIntPtr)(uint)Checked(strideBytes, "strideBytes");
            d.triangles = triangles;
            d.triangle_index_count = (UIntPtr)(uint)Checked(triangleIndexCount, "triangleIndexCount");
            return AddMesh(ref d);
        }

        /// <summary>Packed xyz floats (positions.Length / 3 positions) and index triples; the
        /// arrays are pinned, not copied, during the call.</summary>
        public MeshId AddMesh(float[] positions, uint[] triangles)
        {
            if (positions == null) throw new ArgumentNullException("positions");
            if (positions.Length % 3 != 0) throw new ArgumentException("positions.Length is not a multiple of 3", "positions");
            fixed (float* p = positions)
            fixed (uint* t = triangles)
                return AddMesh(p, positions.Length / 3, 12, t, triangles == null ? 0 : triangles.Length);
        }

        /// <summary>Positions inside a float array at a stride in floats (e.g. 6 for x y z nx ny nz).</summary>
        public MeshId AddMesh(float[] vertexBuffer, int positionCount, int strideFloats, uint[] triangles)
        {
            if (vertexBuffer == null) throw new ArgumentNullException("vertexBuffer");
            if (positionCount < 0 || strideFloats < 3 ||
                (positionCount > 0 && (long)(positionCount - 1) * strideFloats + 3 > vertexBuffer.Length))
                throw new ArgumentException("vertexBuffer holds fewer than positionCount vertices at this stride");
            fixed (float* p = vertexBuffer)
            fixed (uint* t = triangles)
                return AddMesh(p, positionCount, strideFloats * 4, t, triangles == null ? 0 : triangles.Length);
        }

#if !PICKCUBE_NO_SPAN
        /// <summary>Packed xyz floats from a span (e.g. MemoryMarshal.Cast&lt;Vector3, float&gt;).</summary>
        public MeshId AddMesh(ReadOnlySpan<float> positions, ReadOnlySpan<uint> triangles)
        {
            if (positions.Length % 3 != 0) throw new ArgumentException("positions.Length is not a multiple of 3", "positions");
            fixed (float* p = &MemoryMarshal.GetReference(positions))
            fixed (uint* t = &MemoryMarshal.GetReference(triangles))
                return AddMesh(positions.Length == 0 ? null : p, positions.Length / 3, 12,
                               triangles.Length == 0 ? null : t, triangles.Length);
        }
#endif

        static int Checked(int v, string name)
        {
            if (v < 0) throw new ArgumentOutOfRangeException(name);
            return v;
        }

        public void RemoveMesh(MeshId mesh) { Library.Check(Api.pickcube_scene_remove_mesh(Live(), mesh.Value)); }

        public ObjectId AddObject(MeshId mesh, PickcubeTransform transform, ulong userData = 0)
        {
            ulong id;
            Library.Check(Api.pickcube_scene_add_object(Live(), mesh.Value, &transform, userData, &id));
            return new ObjectId(id);
        }

        public ObjectId AddObject(MeshId mesh, ulong userData = 0)
        {
            ulong id;
            Library.Check(Api.pickcube_scene_add_object(Live(), mesh.Value, null, userData, &id));
            return new ObjectId(id);
        }

        public void SetTransform(ObjectId obj, PickcubeTransform transform)
        {
            Library.Check(Api.pickcube_object_set_transform(Live(), obj.Value, &transform));
        }

        public void SetMask(ObjectId obj, uint mask) { Library.Check(Api.pickcube_object_set_mask(Live(), obj.Value, mask)); }

        public void SetUserData(ObjectId obj, ulong userData)
        {
            Library.Check(Api.pickcube_object_set_user_data(Live(), obj.Value, userData));
        }

        public void RemoveObject(ObjectId obj) { Library.Check(Api.pickcube_scene_remove_object(Live(), obj.Value)); }

        /// <summary>Publishes the edits to picks.</summary>
        public void Commit() { Library.Check(Api.pickcube_scene_commit(Live())); }
    }

    /// <summary>A cursor (a VR hand, a 3D mouse): pick settings, buffers and statistics. One
    /// thread at a time.</summary>
    public sealed unsafe class Cursor : IDisposable
    {
        readonly CursorHandle handle;
        PickcubeHit[] hitBuffer = new PickcubeHit[16];
        PickcubeSnapCandidate[] candidateBuffer = new PickcubeSnapCandidate[16];

        public Cursor(PickcubeCursorDesc desc)
        {
            Library.EnsureCompatible();
            IntPtr p;
            handle = new CursorHandle();
            Library.Check(Api.pickcube_cursor_create(&desc, &p));
            handle.Set(p);
        }

        /// <summary>A cube cursor of half-size pickDistance with the other settings at their defaults.</summary>
        public Cursor(double pickDistance) : this(WithDistance(pickDistance)) { }

        static PickcubeCursorDesc WithDistance(double d)
        {
            Library.EnsureCompatible();
            PickcubeCursorDesc desc = Api.pickcube_cursor_desc_default();
            desc.pick_distance = d;
            return desc;
        }

        public static PickcubeCursorDesc DefaultDesc() { return Api.pickcube_cursor_desc_default(); }
        public static PickcubeSnapDesc DefaultSnapDesc() { return Api.pickcube_snap_desc_default(); }

        public bool IsDisposed { get { return handle.IsClosed; } }
        public void Dispose() { handle.Dispose(); }

        public IntPtr DangerousGetHandle() { return Live(); }

        IntPtr Live()
        {
            if (handle.IsClosed || handle.IsInvalid) throw new ObjectDisposedException("Pickcube.Cursor");
            return handle.DangerousGetHandle();
        }

        static IntPtr SceneOf(Scene scene)
        {
            if (scene == null) throw new ArgumentNullException("scene");
            return scene.DangerousGetHandle();
        }

        /// <summary>Replaces the settings (the old ones stay on failure).</summary>
        public void SetDesc(PickcubeCursorDesc desc) { Library.Check(Api.pickcube_cursor_set_desc(Live(), &desc)); }

        public void Reset() { Library.Check(Api.pickcube_cursor_reset(Live())); }

        public PickcubeCursorStats Stats
        {
            get
            {
                PickcubeCursorStats s;
                Library.Check(Api.pickcube_cursor_stats(Live(), &s));
                return s;
            }
        }

        /// <summary>The best entity in the pick region around position (Kind None when nothing).</summary>
        public Hit Pick(Scene scene, PickcubeVec3d position)
        {
            PickcubeHit h;
            Library.Check(Api.pickcube_cursor_pick(Live(), SceneOf(scene), position, &h));
            return Hit.From(ref h);
        }

        public Hit Pick(Scene scene, double x, double y, double z) { return Pick(scene, new PickcubeVec3d(x, y, z)); }

        /// <summary>Ray pick; maxDistance = double.PositiveInfinity for no limit.</summary>
        public Hit PickRay(Scene scene, PickcubeVec3d origin, PickcubeVec3d direction,
                           double maxDistance = double.PositiveInfinity)
        {
            return RayHit(scene, origin, direction, maxDistance, false);
        }

        /// <summary>The first surface the ray meets, no pick region (a face hit whose Distance is
        /// the distance along the ray; Kind None when the ray meets nothing).</summary>
        public Hit Raycast(Scene scene, PickcubeVec3d origin, PickcubeVec3d direction,
                           double maxDistance = double.PositiveInfinity)
        {
            return RayHit(scene, origin, direction, maxDistance, true);
        }

        Hit RayHit(Scene scene, PickcubeVec3d origin, PickcubeVec3d direction, double maxDistance,
                   bool surfaceOnly)
        {
            PickcubeRay ray;
            ray.origin = origin; ray.direction = direction; ray.max_distance = maxDistance;
            PickcubeHit h;
            Library.Check(surfaceOnly
                ? Api.pickcube_cursor_raycast(Live(), SceneOf(scene), &ray, &h)
                : Api.pickcube_cursor_pick_ray(Live(), SceneOf(scene), &ray, &h));
            return Hit.From(ref h);
        }

        /// <summary>Every entity in the region, best first (allocates the result array).</summary>
        public Hit[] PickAll(Scene scene, PickcubeVec3d position)
        {
            int n = PickAllRaw(scene, position);
            var result = new Hit[n];
            for (int i = 0; i < n; i++) result[i] = Hit.From(ref hitBuffer[i]);
            return result;
        }

        /// <summary>Every entity in the region into a caller buffer without allocating: returns
        /// how many there are (only the first hits.Length are written).</summary>
        public int PickAll(Scene scene, PickcubeVec3d position, Hit[] hits)
        {
            if (hits == null) throw new ArgumentNullException("hits");
            int n = PickAllRaw(scene, position);
            for (int i = 0; i < n && i < hits.Length; i++) hits[i] = Hit.From(ref hitBuffer[i]);
            return n;
        }

        int PickAllRaw(Scene scene, PickcubeVec3d position)
        {
            IntPtr c = Live(), s = SceneOf(scene);
            for (;;)
            {
                UIntPtr count;
                int status;
                fixed (PickcubeHit* p = hitBuffer)
                    status = Api.pickcube_cursor_pick_all(c, s, position, p, (UIntPtr)(uint)hitBuffer.Length, &count);
                if (status == Api.PICKCUBE_ERROR_BUFFER_TOO_SMALL)
                {
                    hitBuffer = new PickcubeHit[(int)(uint)count];
                    continue;
                }
                Library.Check(status);
                return (int)(uint)count;
            }
        }

        /// <summary>The best snap point around position (IsNone when nothing).</summary>
        public Snap Snap(Scene scene, PickcubeVec3d position, PickcubeSnapDesc desc)
        {
            PickcubeSnap s;
            Library.Check(Api.pickcube_cursor_snap(Live(), SceneOf(scene), position, &desc, &s));
            return Pickcube.Snap.From(ref s);
        }

        public Snap SnapRay(Scene scene, PickcubeVec3d origin, PickcubeVec3d direction, PickcubeSnapDesc desc,
                            double maxDistance = double.PositiveInfinity)
        {
            PickcubeRay ray;
            ray.origin = origin; ray.direction = direction; ray.max_distance = maxDistance;
            PickcubeSnap s;
            Library.Check(Api.pickcube_cursor_snap_ray(Live(), SceneOf(scene), &ray, &desc, &s));
            return Pickcube.Snap.From(ref s);
        }

        /// <summary>Every snap candidate, ranked, the winner first.</summary>
        public Snap[] SnapCandidates(Scene scene, PickcubeVec3d position, PickcubeSnapDesc desc)
        {
            IntPtr c = Live(), sc = SceneOf(scene);
            for (;;)
            {
                UIntPtr count;
                int status;
                fixed (PickcubeSnapCandidate* p = candidateBuffer)
                    status = Api.pickcube_cursor_snap_candidates(c, sc, position, &desc, p,
                        (UIntPtr)(uint)candidateBuffer.Length, &count);
                if (status == Api.PICKCUBE_ERROR_BUFFER_TOO_SMALL)
                {
                    candidateBuffer = new PickcubeSnapCandidate[(int)(uint)count];
                    continue;
                }
                Library.Check(status);
                int n = (int)(uint)count;
                var result = new Snap[n];
                for (int i = 0; i < n; i++) result[i] = Pickcube.Snap.From(ref candidateBuffer[i]);
                return result;
            }
        }

        /// <summary>Special snap points of an object (mesh input coordinates); empty removes them.</summary>
        public void SetSpecialPoints(ObjectId obj, PickcubeVec3d[] points)
        {
            int n = points == null ? 0 : points.Length;
            fixed (PickcubeVec3d* p = points)
                Library.Check(Api.pickcube_cursor_set_special_points(Live(), obj.Value, p, (UIntPtr)(uint)n));
        }

        /// <summary>Exact circles for edges of a mesh (from a B-rep); empty removes them.</summary>
        public void SetEdgeCircles(MeshId mesh, PickcubeEdgeCircle[] circles)
        {
            int n = circles == null ? 0 : circles.Length;
            fixed (PickcubeEdgeCircle* p = circles)
                Library.Check(Api.pickcube_cursor_set_edge_circles(Live(), mesh.Value, p, (UIntPtr)(uint)n));
        }
    }
}
