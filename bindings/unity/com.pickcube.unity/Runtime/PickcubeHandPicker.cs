// A VR hand that picks and snaps: put it on any GameObject, set `hand` to the controller's
// transform and `targets` to the MeshFilters that can be picked. Every frame the hand's
// pick cube (half-size `pickDistance`, oriented like the hand) is placed at the hand; the
// best vertex, edge or face inside wins (vertex over edge over face), and with `snap` on the
// best snap point (endpoint, midpoint, centre, ...) within `snapTolerance` is found too. The
// result is in `CurrentHit` / `CurrentSnap`, logged when it changes, and drawn with gizmos
// (the pick cube, the hit point coloured by kind, the normal, the snap marker and guide).
//
// Moving targets: a target whose transform changed is moved in the scene
// (pickcube_object_set_transform, no mesh rebuild) and the scene is committed once.
// Native handles are released in OnDisable (also before a domain reload in the editor).
using UnityEngine;
using Pickcube.Native;

namespace Pickcube
{
    public class PickcubeHandPicker : MonoBehaviour
    {
        public Transform hand;
        public MeshFilter[] targets = new MeshFilter[0];
        public float pickDistance = 0.02f;
        public bool snap = true;
        public float snapTolerance = 0.03f;
        public bool logChanges = true;

        public Hit CurrentHit;
        public Snap CurrentSnap;

        Scene scene;
        Cursor cursor;
        ObjectId[] objects = new ObjectId[0];
        Quaternion lastRotation;
        PickcubeSnapDesc snapDesc;

        void OnEnable()
        {
            scene = new Scene();
            objects = new ObjectId[targets.Length];
            for (int i = 0; i < targets.Length; i++)
            {
                MeshFilter f = targets[i];
                if (f == null || f.sharedMesh == null) continue;
                MeshId mesh = scene.AddMesh(f.sharedMesh);
                // user data: the target's index, so a hit names its MeshFilter.
                objects[i] = scene.AddObject(mesh, f.transform.localToWorldMatrix.ToPickcube(), (ulong)i);
                f.transform.hasChanged = false;
            }
            scene.Commit();
            PickcubeCursorDesc desc = Cursor.DefaultDesc();
            desc.pick_distance = pickDistance;
            lastRotation = hand != null ? hand.rotation : Quaternion.identity;
            desc.orientation = lastRotation.ToPickcube();
            cursor = new Cursor(desc);
            snapDesc = Cursor.DefaultSnapDesc();
        }

        void OnDisable()
        {
            if (cursor != null) cursor.Dispose();
            if (scene != null) scene.Dispose();
            cursor = null;
            scene = null;
        }

        void Update()
        {
            if (scene == null || cursor == null || hand == null) return;
            bool moved = false;
            for (int i = 0; i < targets.Length; i++)
            {
                MeshFilter f = targets[i];
                if (f == null || objects[i].Value == 0 || !f.transform.hasChanged) continue;
                scene.SetTransform(objects[i], f.transform.localToWorldMatrix.ToPickcube());
                f.transform.hasChanged = false;
                moved = true;
            }
            if (moved) scene.Commit();

            if (Quaternion.Angle(hand.rotation, lastRotation) > 0.5f)
            {
                PickcubeCursorDesc desc = Cursor.DefaultDesc();
                desc.pick_distance = pickDistance;
                lastRotation = hand.rotation;
                desc.orientation = lastRotation.ToPickcube();
                cursor.SetDesc(desc);
            }

            PickcubeVec3d at = hand.position.ToPickcube();
            Hit hit = cursor.Pick(scene, at);
            if (logChanges && (hit.Kind != CurrentHit.Kind || hit.Element != CurrentHit.Element || hit.Object != CurrentHit.Object))
            {
                if (hit.Kind == EntityKind.None) Debug.Log("pickcube: nothing under the hand");
                else Debug.Log("pickcube: " + hit.Kind + " " + hit.Element + " of " + NameOf(hit) + " at " + hit.Point.ToVector3());
            }
            CurrentHit = hit;

            if (snap)
            {
                snapDesc.tolerance = snapTolerance;
                CurrentSnap = cursor.Snap(scene, at, snapDesc);
            }
        }

        string NameOf(Hit hit)
        {
            ulong i = hit.UserData;
            return i < (ulong)targets.Length && targets[i] != null ? targets[i].name : "object " + hit.Object.Value;
        }

        void OnDrawGizmos()
        {
            if (hand == null) return;
            Gizmos.color = Color.white;
            Gizmos.matrix = Matrix4x4.TRS(hand.position, hand.rotation, Vector3.one);
            Gizmos.DrawWireCube(Vector3.zero, Vector3.one * (2 * pickDistance));
            Gizmos.matrix = Matrix4x4.identity;
            if (CurrentHit.Kind != EntityKind.None)
            {
                Vector3 p = CurrentHit.Point.ToVector3();
                Gizmos.color = PickcubeUnity.GizmoColor(CurrentHit.Kind);
                Gizmos.DrawSphere(p, pickDistance * 0.25f);
                Gizmos.DrawLine(hand.position, p);
                if (CurrentHit.Kind == EntityKind.Face)
                    Gizmos.DrawRay(p, CurrentHit.Normal.ToVector3() * (4 * pickDistance));
            }
            if (snap && !CurrentSnap.IsNone)
            {
                Vector3 s = CurrentSnap.Point.ToVector3();
                Gizmos.color = Color.magenta;
                Gizmos.DrawWireCube(s, Vector3.one * (0.5f * snapTolerance));
                if (CurrentSnap.GuideKind == Api.PICKCUBE_SNAP_GUIDE_LINE)
                    Gizmos.DrawLine(CurrentSnap.GuideFrom.ToVector3(), CurrentSnap.GuideTo.ToVector3());
                else if (CurrentSnap.GuideKind == Api.PICKCUBE_SNAP_GUIDE_CIRCLE)
                    Gizmos.DrawWireSphere(CurrentSnap.GuideCentre.ToVector3(), (float)CurrentSnap.GuideRadius);
            }
        }
    }
}
