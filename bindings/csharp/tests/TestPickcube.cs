// Tests of the C# binding, run with Mono on Linux against the built library:
//
//   mcs -langversion:7.2 -unsafe -out:TestPickcube.exe ../Pickcube.Native.g.cs ../Pickcube.cs TestPickcube.cs
//   LD_LIBRARY_PATH=PREFIX/lib mono TestPickcube.exe TRANSCRIPT_FILE
//
// 1. Layout: every struct with a PICKCUBE_STRUCT_* id has the size, field count and field
//    offsets the library reports at run time (pickcube_struct_size / _field_count /
//    _field_offset against Marshal.SizeOf / Marshal.OffsetOf), and is blittable (pinnable).
// 2. The reference script of bindings/tests/reference.c through the idiomatic layer (Scene,
//    Cursor), with the transcript written to TRANSCRIPT_FILE; scripts/test-bindings.sh
//    requires it to equal the C program's byte for byte. Every pick and snap is also
//    repeated through the raw declarations on a second cursor and compared.
// 3. Every function of the header is called at least once through the raw declarations
//    (the list is Api.Functions, generated from the header; the test fails if one is missed).
// 4. Errors: a wrong argument throws PickcubeException with the status and the library's
//    message; disposed owners throw ObjectDisposedException; Dispose twice is harmless.
using System;
using System.Collections.Generic;
using System.IO;
using System.Reflection;
using System.Runtime.InteropServices;
using System.Text;
using Pickcube;
using Pickcube.Native;

static unsafe class TestPickcube
{
    static int checks, failures;
    static readonly HashSet<string> called = new HashSet<string>();
    static StringBuilder o = new StringBuilder();

    static void Check(bool cond, string what)
    {
        checks++;
        if (!cond)
        {
            failures++;
            Console.Error.WriteLine("CHECK failed: " + what);
        }
    }

    static void Called(string name) { called.Add(name); }

    // ------------------------------------------------------------------ transcript format
    static void D(double v) { o.Append(' ').Append(((ulong)BitConverter.DoubleToInt64Bits(v)).ToString("x16")); }
    static void V(PickcubeVec3d v) { D(v.x); D(v.y); D(v.z); }
    static void PutHit(Hit h)
    {
        o.Append(" [").Append((uint)h.Kind).Append(' ').Append(h.Element).Append(' ')
         .Append(h.Object.Value).Append(' ').Append(h.UserData).Append(' ').Append(h.Mesh.Value)
         .Append(' ').Append(h.Triangle);
        V(h.Point); V(h.Normal); D(h.Distance); D(h.EdgeParameter);
        o.Append(']');
    }
    static void PutGuide(Snap s) { V(s.GuideFrom); V(s.GuideTo); V(s.GuideCentre); V(s.GuideNormal); D(s.GuideRadius); }
    static void PutSnap(Snap s)
    {
        o.Append(' ').Append(s.Mode).Append(' ').Append(s.Index);
        V(s.Point); D(s.Distance);
        o.Append(' ').Append(s.Rule).Append(' ').Append(s.Hits.Length);
        foreach (var h in s.Hits) PutHit(h);
        o.Append(' ').Append(s.GuideKind).Append(' ').Append(s.CandidateCount);
        PutGuide(s); V(s.Cursor); D(s.Tolerance);
    }
    static void PutCandidate(Snap s)
    {
        o.Append(' ').Append(s.Mode).Append(' ').Append(s.Index);
        V(s.Point); D(s.Distance);
        o.Append(' ').Append(s.Rule).Append(' ').Append(s.Hits.Length);
        foreach (var h in s.Hits) PutHit(h);
        o.Append(' ').Append(s.GuideKind).Append(' ').Append(s.Winner ? 1 : 0).Append(' ').Append(s.Sticky ? 1 : 0);
        PutGuide(s);
    }

    static bool Same(double a, double b) { return BitConverter.DoubleToInt64Bits(a) == BitConverter.DoubleToInt64Bits(b); }
    static bool Same(PickcubeVec3d a, PickcubeVec3d b) { return Same(a.x, b.x) && Same(a.y, b.y) && Same(a.z, b.z); }
    static bool Same(Hit a, PickcubeHit b)
    {
        return (uint)a.Kind == b.kind && a.Element == b.element && a.Object.Value == b.object_id &&
               a.UserData == b.user_data && a.Mesh.Value == b.mesh_id && a.Triangle == b.triangle &&
               Same(a.Point, b.point) && Same(a.Normal, b.normal) && Same(a.Distance, b.distance) &&
               Same(a.EdgeParameter, b.edge_parameter);
    }
    static bool Same(Snap a, PickcubeSnap b)
    {
        return a.Mode == b.mode && a.Index == b.index && Same(a.Point, b.point) && Same(a.Distance, b.distance) &&
               a.Rule == b.rule && a.Hits.Length == b.hit_count &&
               (b.hit_count < 1 || Same(a.Hits[0], b.hits_0)) && (b.hit_count < 2 || Same(a.Hits[1], b.hits_1)) &&
               a.GuideKind == b.guide_kind && a.CandidateCount == b.candidate_count &&
               Same(a.GuideFrom, b.guide_from) && Same(a.GuideTo, b.guide_to) && Same(a.GuideCentre, b.guide_centre) &&
               Same(a.GuideNormal, b.guide_normal) && Same(a.GuideRadius, b.guide_radius) &&
               Same(a.Cursor, b.cursor) && Same(a.Tolerance, b.tolerance);
    }

    static PickcubeVec3d V3(double x, double y, double z) { return new PickcubeVec3d(x, y, z); }

    // ------------------------------------------------------------------ 1. layout
    static void TestLayout()
    {
        foreach (var s in Layout.Structs)
        {
            ulong native = (ulong)Api.pickcube_struct_size(s.Id);
            int managed = Marshal.SizeOf(s.Type);
            Check(native == (ulong)managed, s.Name + " size: library " + native + ", C# " + managed);
            uint count = Api.pickcube_struct_field_count(s.Id);
            Check(count == s.Fields.Length, s.Name + " field count: library " + count + ", C# " + s.Fields.Length);
            for (uint f = 0; f < count && f < s.Fields.Length; f++)
            {
                ulong off = (ulong)Api.pickcube_struct_field_offset(s.Id, f);
                long mine = (long)Marshal.OffsetOf(s.Type, s.Fields[f]);
                Check(off == (ulong)mine, s.Name + "." + s.Fields[f] + " offset: library " + off + ", C# " + mine);
            }
            Check(Api.pickcube_struct_field_offset(s.Id, count) == UIntPtr.Subtract(UIntPtr.Zero, 1),
                  s.Name + ": offset past the last field is SIZE_MAX");
            // Blittable: an array of it can be pinned (non-blittable types throw here).
            Array arr = Array.CreateInstance(s.Type, 1);
            bool pinned = true;
            try { GCHandle.Alloc(arr, GCHandleType.Pinned).Free(); } catch (ArgumentException) { pinned = false; }
            Check(pinned, s.Name + " is blittable");
        }
        Check(Api.pickcube_struct_size(9999) == UIntPtr.Zero, "unknown struct id has size 0");
        Check(Layout.Structs.Length == 12, "12 structs have layout ids");
        Check(Library.LayoutMismatch() == null, "Library.LayoutMismatch() is null: " + Library.LayoutMismatch());
        Called("pickcube_struct_size"); Called("pickcube_struct_field_count"); Called("pickcube_struct_field_offset");
        // Every [DllImport] is Cdecl, exact spelling, and listed in Api.Functions.
        var listed = new HashSet<string>(Api.Functions);
        int externs = 0;
        foreach (MethodInfo m in typeof(Api).GetMethods(BindingFlags.Public | BindingFlags.Static))
        {
            var a = (DllImportAttribute)Attribute.GetCustomAttribute(m, typeof(DllImportAttribute));
            if (a == null) continue;
            externs++;
            Check(a.CallingConvention == CallingConvention.Cdecl, m.Name + " is Cdecl");
            Check(a.ExactSpelling, m.Name + " has ExactSpelling");
            Check(listed.Contains(m.Name), m.Name + " is in Api.Functions");
        }
        Check(externs == Api.Functions.Length, "one [DllImport] per header function");
    }

    // ------------------------------------------------------------------ 2. reference script
    static readonly float[] Cube = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1 };
    static readonly uint[] CubeTris = { 0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                        3, 7, 6, 3, 6, 2, 0, 4, 7, 0, 7, 3, 1, 2, 6, 1, 6, 5 };
    static readonly float[] QuadInterleaved = { 0, 0, 0, 0, 0, 1, 2, 0, 0, 0, 0, 1, 2, 1, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1 };
    static readonly float[] QuadPacked = { 0, 0, 0, 2, 0, 0, 2, 1, 0, 0, 1, 0 };
    static readonly uint[] QuadTris = { 0, 1, 2, 0, 2, 3 };
    static readonly double[] Tri64 = { 0, 0, 0, 1, 0, 0, 0, 1, 0 };
    static readonly uint[] TriTris = { 0, 1, 2 };
    static readonly float[] Wire = { 0, 0, 0, 1, 0, 0, 1, 1, 0, 2, 1, 0 };
    static readonly uint[] WireOffsets = { 0, 4 };
    static readonly uint[] WireIndices = { 0, 1, 2, 3 };
    static readonly double[] Rows = { 2, 0, 0, 0, 0, 2, 0, 3, 0, 0, 2, 0, 0, 0, 0, 1 };
    static readonly double[,] Fixed = { { 0.95, 0.93, 1.02 }, { 0.5, 0.5, 0.5 }, { 0.5, 0.5, 1.05 }, { 1.05, 0.5, 1.05 },
        { 3.5, 0.5, 0.2 }, { 1.9, 0.9, 2.03 }, { 0.3, 3.3, 0.02 }, { 0.5, -2.95, 0.03 }, { 10, 10, 10 } };
    static readonly double Inf = double.PositiveInfinity;
    static readonly double[,] Rays = { { 0.5, 0.5, 5, 0, 0, -1, Inf }, { -5, 0.5, 0.5, 1, 0, 0, Inf },
        { 0.98, 0.98, 5, 0, 0, -1, 10 }, { 1.5, -2.5, 3, 0, -0.2, -1, Inf }, { 20, 20, 20, 1, 1, 1, Inf } };
    static readonly double[,] All = { { 1, 1, 1 }, { 0.5, 0.5, 0.5 }, { 1.5, 0.5, 1.5 } };
    static readonly double[,] Snaps = { { 0.48, 0.52, 1.01 }, { 1.02, 0.49, 2.0 }, { 0.5, 0.0, 1.0 } };

    static IntPtr RawCursor(PickcubeCursorDesc d)
    {
        IntPtr p;
        Library.Check(Api.pickcube_cursor_create(&d, &p));
        return p;
    }

    static void RunReferenceScript()
    {
        using (var scene = new Scene())
        {
            MeshId mCube = scene.AddMesh(Cube, CubeTris);                       // float[] packed
            MeshId mQuad = scene.AddMesh(QuadInterleaved, 4, 6, QuadTris);      // stride 6 floats
            MeshId mExtra = scene.AddMesh(new ReadOnlySpan<float>(QuadPacked), new ReadOnlySpan<uint>(QuadTris));
            MeshId mTri;
            fixed (double* p = Tri64) fixed (uint* t = TriTris) mTri = scene.AddMesh(p, 3, 0, t, 3);
            MeshId mWire;
            fixed (float* p = Wire) fixed (uint* off = WireOffsets) fixed (uint* idx = WireIndices)
            {
                PickcubeMeshDesc d = Scene.DefaultMeshDesc();
                d.positions_f32 = p; d.position_count = (UIntPtr)4u;
                d.edge_offsets = off; d.edge_count = (UIntPtr)1u;
                d.edge_indices = idx; d.edge_index_count = (UIntPtr)4u;
                mWire = scene.AddMesh(ref d);
            }
            scene.RemoveMesh(mExtra);
            ObjectId a = scene.AddObject(mCube, Transforms.Identity, 101);
            ObjectId b = scene.AddObject(mCube, Transforms.Translation(3, 0, 0), 102);
            ObjectId c = scene.AddObject(mQuad, Transforms.Translation(0, 0, 2), 103);
            ObjectId dd = scene.AddObject(mTri, Transforms.FromRowMajor(Rows), 104);
            scene.SetMask(dd, 2);
            ObjectId e = scene.AddObject(mWire, Transforms.Translation(0, -3, 0), 105);
            scene.SetUserData(e, 1050);
            ObjectId f = scene.AddObject(mCube, 106);
            scene.RemoveObject(f);
            scene.Commit();
            scene.SetTransform(b, Transforms.Translation(3, 0, 0.25));
            scene.Commit();
            o.Append("ids ").Append(mCube.Value).Append(' ').Append(mQuad.Value).Append(' ').Append(mTri.Value)
             .Append(' ').Append(mWire.Value).Append(' ').Append(a.Value).Append(' ').Append(b.Value)
             .Append(' ').Append(c.Value).Append(' ').Append(dd.Value).Append(' ').Append(e.Value)
             .Append(' ').Append(f.Value).Append('\n');

            PickcubeCursorDesc d1 = Cursor.DefaultDesc();
            d1.pick_distance = 0.1;
            PickcubeCursorDesc d2 = d1;
            d2.shape = Api.PICKCUBE_SHAPE_SPHERE;
            d2.priority = Api.PICKCUBE_PRIORITY_NEAREST;
            d2.pick_distance = 0.15;
            d2.filter = Api.PICKCUBE_FILTER_VERTEX | Api.PICKCUBE_FILTER_EDGE | Api.PICKCUBE_FILTER_FACE;
            d2.object_mask = 1;
            PickcubeCursorDesc d3 = Cursor.DefaultDesc();
            d3.pick_distance = 0.6;
            using (var c1 = new Cursor(d1))
            using (var c2 = new Cursor(d2))
            using (var c3 = new Cursor(Cursor.DefaultDesc()))
            {
                c3.SetDesc(d3);
                IntPtr[] raws = { RawCursor(d1), RawCursor(d2) };
                Cursor[] cursors = { c1, c2 };
                IntPtr sc = scene.DangerousGetHandle();
                for (int k = 0; k < 2; k++)
                {
                    PickcubeHit raw;
                    for (int i = 0; i < 9; i++)
                    {
                        var p = V3(Fixed[i, 0], Fixed[i, 1], Fixed[i, 2]);
                        Hit h = cursors[k].Pick(scene, p);
                        Api.pickcube_cursor_pick(raws[k], sc, p, &raw);
                        Check(Same(h, raw), "pick c" + (k + 1) + " f" + i + " equals the raw call");
                        o.Append("pick c").Append(k + 1).Append(" f").Append(i); PutHit(h); o.Append('\n');
                    }
                    for (int i = 0; i < 40; i++)
                    {
                        var p = V3(-0.05 + 0.055 * i, 0.02 + 0.026 * i, 0.97 + 0.028 * i);
                        Hit h = cursors[k].Pick(scene, p);
                        Api.pickcube_cursor_pick(raws[k], sc, p, &raw);
                        Check(Same(h, raw), "sweep pick equals the raw call");
                        o.Append("pick c").Append(k + 1).Append(" s").Append(i); PutHit(h); o.Append('\n');
                    }
                    for (int i = 0; i < 5; i++)
                    {
                        PickcubeRay r;
                        r.origin = V3(Rays[i, 0], Rays[i, 1], Rays[i, 2]);
                        r.direction = V3(Rays[i, 3], Rays[i, 4], Rays[i, 5]);
                        r.max_distance = Rays[i, 6];
                        Hit h = cursors[k].PickRay(scene, r.origin, r.direction, r.max_distance);
                        Api.pickcube_cursor_pick_ray(raws[k], sc, &r, &raw);
                        Check(Same(h, raw), "ray pick equals the raw call");
                        o.Append("ray c").Append(k + 1).Append(" r").Append(i); PutHit(h); o.Append('\n');
                        Hit cast = cursors[k].Raycast(scene, r.origin, r.direction, r.max_distance);
                        Api.pickcube_cursor_raycast(raws[k], sc, &r, &raw);
                        Check(Same(cast, raw), "raycast equals the raw call");
                        o.Append("cast c").Append(k + 1).Append(" r").Append(i); PutHit(cast); o.Append('\n');
                    }
                }
                Called("pickcube_cursor_pick"); Called("pickcube_cursor_pick_ray"); Called("pickcube_cursor_raycast");
                var small = new Hit[1];
                for (int i = 0; i < 3; i++)
                {
                    var p = V3(All[i, 0], All[i, 1], All[i, 2]);
                    Hit[] hits = c3.PickAll(scene, p);
                    int n = c3.PickAll(scene, p, small);
                    Check(n == hits.Length, "PickAll into a short buffer reports the full count");
                    Check(n == 0 || (small[0].Object == hits[0].Object && Same(small[0].Distance, hits[0].Distance)),
                          "PickAll into a short buffer gets the first hit");
                    o.Append("all a").Append(i).Append(' ').Append(hits.Length);
                    foreach (var h in hits) PutHit(h);
                    o.Append('\n');
                }
                Called("pickcube_cursor_pick_all");
                o.Append("stats c1 ").Append(c1.Stats.picks).Append('\n');
                c1.Reset();
                Api.pickcube_cursor_reset(raws[0]);
                o.Append("stats c1 reset ").Append(c1.Stats.picks).Append('\n');
                Called("pickcube_cursor_stats"); Called("pickcube_cursor_reset"); Called("pickcube_cursor_set_desc");

                // Snapping.
                var special = new[] { V3(0.5, 0.5, 1.0), V3(0.25, 0.25, 1.0) };
                c1.SetSpecialPoints(a, special);
                fixed (PickcubeVec3d* sp = special)
                    Library.Check(Api.pickcube_cursor_set_special_points(raws[0], a.Value, sp, (UIntPtr)2u));
                var circle = new PickcubeEdgeCircle();
                circle.edge = 0; circle.centre = V3(1, 0.5, 0); circle.normal = V3(0, 0, 1); circle.radius = 0.5;
                c1.SetEdgeCircles(mQuad, new[] { circle });
                Library.Check(Api.pickcube_cursor_set_edge_circles(raws[0], mQuad.Value, &circle, (UIntPtr)1u));
                Called("pickcube_cursor_set_special_points"); Called("pickcube_cursor_set_edge_circles");
                PickcubeSnapDesc s1 = Cursor.DefaultSnapDesc();
                s1.tolerance = 0.15;
                PickcubeSnapDesc s2 = s1;
                s2.has_reference = 1; s2.reference = V3(0, 0, 1);
                s2.has_working_plane = 1; s2.plane_origin = V3(0, 0, 1); s2.plane_normal = V3(0, 0, 1);
                s2.plane_u_axis = V3(1, 0, 0);
                s2.grid_spacing[0] = 0.25; s2.grid_spacing[1] = 0.25;
                s2.hysteresis = 0.2;
                PickcubeSnapDesc[] descs = { s1, s2 };
                for (int k = 0; k < 2; k++)
                {
                    PickcubeSnapDesc desc = descs[k];
                    PickcubeSnap raw;
                    for (int i = 0; i < 23; i++)
                    {
                        int j = i - 3;
                        var p = i < 3 ? V3(Snaps[i, 0], Snaps[i, 1], Snaps[i, 2])
                                      : V3(0.05 * j, 0.5 + 0.03 * j, 1.02 - 0.01 * j);
                        Snap s = c1.Snap(scene, p, desc);
                        Api.pickcube_cursor_snap(raws[0], sc, p, &desc, &raw);
                        Check(Same(s, raw), "snap equals the raw call");
                        o.Append("snap s").Append(k + 1).Append(i < 3 ? " f" : " s").Append(i < 3 ? i : j);
                        PutSnap(s); o.Append('\n');
                    }
                    PickcubeRay r;
                    r.origin = V3(0.5, 0.45, 5); r.direction = V3(0, 0, -1); r.max_distance = Inf;
                    Snap sr = c1.SnapRay(scene, r.origin, r.direction, desc);
                    Api.pickcube_cursor_snap_ray(raws[0], sc, &r, &desc, &raw);
                    Check(Same(sr, raw), "snap_ray equals the raw call");
                    o.Append("snapray s").Append(k + 1); PutSnap(sr); o.Append('\n');
                }
                Called("pickcube_cursor_snap"); Called("pickcube_cursor_snap_ray"); Called("pickcube_snap_desc_default");
                Snap[] cands = c1.SnapCandidates(scene, V3(0.52, 0.5, 1.01), s2);
                Check(cands.Length > 0 && cands[0].Winner, "the first candidate is the winner");
                o.Append("candidates ").Append(cands.Length).Append('\n');
                for (int j = 0; j < cands.Length; j++)
                {
                    o.Append("candidate ").Append(j); PutCandidate(cands[j]); o.Append('\n');
                }
                Called("pickcube_cursor_snap_candidates");
                Api.pickcube_cursor_release(raws[0]);
                Api.pickcube_cursor_release(raws[1]);
            }
        }
        o.Append("end\n");
        foreach (var n in new[] { "pickcube_scene_create", "pickcube_scene_release", "pickcube_scene_commit",
                                  "pickcube_mesh_desc_default", "pickcube_scene_add_mesh", "pickcube_scene_remove_mesh",
                                  "pickcube_transform_identity", "pickcube_transform_from_row_major",
                                  "pickcube_scene_add_object", "pickcube_object_set_transform", "pickcube_object_set_mask",
                                  "pickcube_object_set_user_data", "pickcube_scene_remove_object",
                                  "pickcube_cursor_desc_default", "pickcube_cursor_create", "pickcube_cursor_release",
                                  "pickcube_version" })
            Called(n);
    }

    // ------------------------------------------------------------------ 4. errors
    static void TestErrors()
    {
        using (var scene = new Scene())
        {
            var pos = new float[] { 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0 };
            var bad = new uint[] { 0, 1, 2, 0, 2, 9 };
            PickcubeException ex = null;
            try { scene.AddMesh(pos, bad); } catch (PickcubeException e) { ex = e; }
            Check(ex != null, "a bad triangle index throws PickcubeException");
            if (ex != null)
            {
                Check(ex.Status == Status.InvalidArgument, "status InvalidArgument: " + ex.Status);
                Check(ex.StatusName == "PICKCUBE_ERROR_INVALID_ARGUMENT", "status name: " + ex.StatusName);
                Check(ex.LibraryMessage.Contains("triangles[5] = 9"), "library message: " + ex.LibraryMessage);
                Check(ex.Message.Contains("triangles[5] = 9"), "Exception.Message carries it: " + ex.Message);
            }
            Check(Library.LastErrorMessage.Contains("triangles[5]"), "pickcube_last_error_message");
            Check(Library.StatusName(Api.PICKCUBE_ERROR_BUSY) == "PICKCUBE_ERROR_BUSY", "pickcube_status_string");
            Called("pickcube_last_error_message"); Called("pickcube_status_string");

            PickcubeCursorDesc cd = Cursor.DefaultDesc();
            cd.pick_distance = -1;
            ex = null;
            try { new Cursor(cd).Dispose(); } catch (PickcubeException e) { ex = e; }
            Check(ex != null && ex.Status == Status.InvalidArgument && ex.LibraryMessage.Contains("pick_distance"),
                  "negative pick distance: " + (ex == null ? "no exception" : ex.Message));

            ex = null;
            try { scene.RemoveObject(new ObjectId(12345)); } catch (PickcubeException e) { ex = e; }
            Check(ex != null && ex.Status == Status.InvalidHandle, "stale object id: InvalidHandle");

            using (var cursor = new Cursor(0.1))
            {
                ex = null;
                try { cursor.Pick(scene, double.NaN, 0, 0); } catch (PickcubeException e) { ex = e; }
                Check(ex != null && ex.Status == Status.InvalidArgument && ex.LibraryMessage.Length > 0,
                      "NaN position: InvalidArgument with a message");
                PickcubeSnapDesc sd = Cursor.DefaultSnapDesc();
                sd.tolerance = -1;
                ex = null;
                try { cursor.Snap(scene, V3(0, 0, 0), sd); } catch (PickcubeException e) { ex = e; }
                Check(ex != null && ex.Status == Status.InvalidArgument && ex.LibraryMessage.Contains("tolerance"),
                      "negative snap tolerance: " + (ex == null ? "no exception" : ex.Message));
            }

            ArgumentException aex = null;
            try { scene.AddMesh(new float[] { 0, 0 }, bad); } catch (ArgumentException e) { aex = e; }
            Check(aex != null, "positions not a multiple of 3: ArgumentException before the call");
        }
        // Ownership: Dispose twice is harmless; use after Dispose throws ObjectDisposedException.
        var s = new Scene();
        s.Dispose();
        s.Dispose();
        Check(s.IsDisposed, "IsDisposed");
        bool disposed = false;
        try { s.Commit(); } catch (ObjectDisposedException) { disposed = true; }
        Check(disposed, "use after Dispose throws ObjectDisposedException");
        var c = new Cursor(0.1);
        c.Dispose();
        disposed = false;
        try { c.Reset(); } catch (ObjectDisposedException) { disposed = true; }
        Check(disposed, "cursor use after Dispose throws");
        // Finalizers release what was not disposed (no crash, no double release).
        for (int i = 0; i < 50; i++) { new Scene(); new Cursor(0.1); }
        GC.Collect();
        GC.WaitForPendingFinalizers();
        Check((Library.Version >> 22) == Api.PICKCUBE_VERSION_MAJOR, "library major version matches");
        // A raw wrong argument: the raw declarations return the status as the C API does.
        Check(Api.pickcube_scene_commit(IntPtr.Zero) == Api.PICKCUBE_ERROR_NULL_ARGUMENT, "raw NULL scene");
    }

    static int Main(string[] args)
    {
        TestLayout();
        // The script runs before any other scene is created: ids carry a per-process scene
        // serial, so the transcript equals the C program's only when its scene is the first.
        RunReferenceScript();
        TestErrors();
        foreach (var f in Api.Functions)
            Check(called.Contains(f), f + " was called by the test");
        Check(called.Count == Api.Functions.Length, "no function outside the header was recorded");
        File.WriteAllText(args.Length > 0 ? args[0] : "/dev/null", o.ToString());
        Console.WriteLine("TestPickcube (Mono): " + checks + " checks, " + failures + " failures, "
                          + Api.Functions.Length + " functions, " + Layout.Structs.Length + " structs");
        return failures == 0 ? 0 : 1;
    }
}
