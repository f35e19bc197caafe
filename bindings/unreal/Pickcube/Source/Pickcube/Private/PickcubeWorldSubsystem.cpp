#include "PickcubeWorldSubsystem.h"

#include "Components/StaticMeshComponent.h"
#include "Engine/StaticMesh.h"
#include "GameFramework/Actor.h"
#include "PickcubeModule.h"
#include "StaticMeshResources.h"

THIRD_PARTY_INCLUDES_START
#include "pickcube.h"
THIRD_PARTY_INCLUDES_END

DEFINE_LOG_CATEGORY_STATIC(LogPickcubeSubsystem, Log, All);

// FVector is FVector3d (double X, Y, Z) in UE5: the adapters read it without a copy of
// precision; FVector3f render positions are uploaded as float with their stride.
static_assert(sizeof(FVector3f) == 12, "FVector3f is three floats");

using pickcube_ue::Vec3;

static void LogFailure(const TCHAR* What, PickcubeStatus Status)
{
    UE_LOG(LogPickcubeSubsystem, Warning, TEXT("pickcube %s: %s: %s"), What,
           UTF8_TO_TCHAR(pickcube_status_string(Status)), UTF8_TO_TCHAR(pickcube_last_error_message()));
}

pickcube_ue::Convention UPickcubeWorldSubsystem::Conv() const
{
    switch (Convention)
    {
    case EPickcubeWorldConvention::LeftHandedYUpMetres: return pickcube_ue::Convention::left_handed_y_up_metres();
    case EPickcubeWorldConvention::RightHandedYUpMetres: return pickcube_ue::Convention::right_handed_y_up_metres();
    case EPickcubeWorldConvention::RightHandedZUpMetres: return pickcube_ue::Convention::right_handed_z_up_metres();
    default: return pickcube_ue::Convention::unreal();
    }
}

void UPickcubeWorldSubsystem::Initialize(FSubsystemCollectionBase& Collection)
{
    Super::Initialize(Collection);
}

void UPickcubeWorldSubsystem::Deinitialize()
{
    pickcube_cursor_release(Cursor);
    pickcube_scene_release(Scene);
    Cursor = nullptr;
    Scene = nullptr;
    Meshes.Empty();
    Entries.Empty();
    Super::Deinitialize();
}

TStatId UPickcubeWorldSubsystem::GetStatId() const
{
    RETURN_QUICK_DECLARE_CYCLE_STAT(UPickcubeWorldSubsystem, STATGROUP_Tickables);
}

bool UPickcubeWorldSubsystem::EnsureScene()
{
    if (Scene != nullptr) return true;
    if (!FPickcubeModule::IsAvailable()) return false;
    PickcubeStatus S = pickcube_scene_create(&Scene);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("scene_create"), S); return false; }
    PickcubeCursorDesc Desc = pickcube_cursor_desc_default();
    S = pickcube_cursor_create(&Desc, &Cursor);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("cursor_create"), S); return false; }
    return true;
}

void UPickcubeWorldSubsystem::ToWorldMatrix(const FTransform& T, double Out[16]) const
{
    Conv().transform_to_world(pickcube_ue::from_xyzw(T.GetRotation()), pickcube_ue::from_xyz(T.GetTranslation()),
                              pickcube_ue::from_xyz(T.GetScale3D()), Out);
}

uint64 UPickcubeWorldSubsystem::MeshFor(UStaticMeshComponent* Component)
{
    UStaticMesh* Mesh = Component->GetStaticMesh();
    if (Mesh == nullptr || Mesh->GetRenderData() == nullptr || Mesh->GetRenderData()->LODResources.Num() == 0)
        return 0;
    if (const uint64* Found = Meshes.Find(Mesh)) return *Found;
    // LOD 0 render data: positions are FVector3f in a vertex buffer (uploaded in place, with
    // their stride; the library copies them), indices 16 or 32 bit (copied to 32 bit).
    // Needs CPU access to the mesh data in cooked builds (bAllowCPUAccess on the mesh).
    const FStaticMeshLODResources& Lod = Mesh->GetRenderData()->LODResources[0];
    const FPositionVertexBuffer& Positions = Lod.VertexBuffers.PositionVertexBuffer;
    TArray<uint32> Indices;
    Lod.IndexBuffer.GetCopy(Indices);
    PickcubeMeshDesc Desc = pickcube_mesh_desc_default();
    Desc.positions_f32 = reinterpret_cast<const float*>(&Positions.VertexPosition(0));
    Desc.position_count = Positions.GetNumVertices();
    Desc.position_stride_bytes = Positions.GetStride();
    Desc.triangles = Indices.GetData();
    Desc.triangle_index_count = Indices.Num();
    uint64 Id = 0;
    PickcubeStatus S = pickcube_scene_add_mesh(Scene, &Desc, &Id);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("add_mesh"), S); return 0; }
    Meshes.Add(Mesh, Id);
    return Id;
}

int32 UPickcubeWorldSubsystem::RegisterActor(AActor* Actor)
{
    if (Actor == nullptr || !EnsureScene()) return 0;
    TArray<UStaticMeshComponent*> Components;
    Actor->GetComponents<UStaticMeshComponent>(Components);
    int32 Added = 0;
    for (UStaticMeshComponent* Component : Components)
    {
        const uint64 Mesh = MeshFor(Component);
        if (Mesh == 0) continue;
        PickcubeTransform T;
        const FTransform World = Component->GetComponentTransform();
        ToWorldMatrix(World, T.m);
        FEntry Entry;
        Entry.Component = Component;
        Entry.LastTransform = World;
        PickcubeStatus S = pickcube_scene_add_object(Scene, Mesh, &T, static_cast<uint64>(Entries.Num()) + 1, &Entry.Object);
        if (S != PICKCUBE_OK) { LogFailure(TEXT("add_object"), S); continue; }
        Entries.Add(Entry);
        ++Added;
    }
    bDirty |= Added > 0;
    return Added;
}

void UPickcubeWorldSubsystem::UnregisterActor(AActor* Actor)
{
    if (Scene == nullptr) return;
    for (FEntry& Entry : Entries)
    {
        UStaticMeshComponent* C = Entry.Component.Get();
        if (Entry.Object != 0 && (C == nullptr || C->GetOwner() == Actor))
        {
            pickcube_scene_remove_object(Scene, Entry.Object);
            Entry.Object = 0;  // the slot stays so user_data indices remain valid
            bDirty = true;
        }
    }
}

void UPickcubeWorldSubsystem::Tick(float DeltaTime)
{
    if (Scene == nullptr) return;
    for (FEntry& Entry : Entries)
    {
        UStaticMeshComponent* C = Entry.Component.Get();
        if (Entry.Object == 0) continue;
        if (C == nullptr)
        {
            pickcube_scene_remove_object(Scene, Entry.Object);
            Entry.Object = 0;
            bDirty = true;
            continue;
        }
        const FTransform& Now = C->GetComponentTransform();
        if (!Now.Equals(Entry.LastTransform, 0.0))
        {
            PickcubeTransform T;
            ToWorldMatrix(Now, T.m);
            if (pickcube_object_set_transform(Scene, Entry.Object, &T) == PICKCUBE_OK) bDirty = true;
            Entry.LastTransform = Now;
        }
    }
    if (bDirty)
    {
        PickcubeStatus S = pickcube_scene_commit(Scene);
        if (S != PICKCUBE_OK) LogFailure(TEXT("commit"), S);
        bDirty = false;
    }
}

FPickcubeHit UPickcubeWorldSubsystem::ConvertHit(const PickcubeHit& H) const
{
    FPickcubeHit R;
    const pickcube_ue::Convention C = Conv();
    R.Kind = static_cast<EPickcubeEntityKind>(H.kind);
    if (H.kind == PICKCUBE_ENTITY_NONE) return R;
    R.Element = static_cast<int32>(H.element);
    R.Triangle = H.triangle == PICKCUBE_NO_INDEX ? -1 : static_cast<int32>(H.triangle);
    R.Location = pickcube_ue::to_xyz<FVector>(C.point_from_world(Vec3{H.point.x, H.point.y, H.point.z}));
    R.Normal = pickcube_ue::to_xyz<FVector>(C.normal_from_world(Vec3{H.normal.x, H.normal.y, H.normal.z}));
    R.Distance = C.distance_from_world(H.distance);
    const int64 Index = static_cast<int64>(H.user_data) - 1;
    if (Entries.IsValidIndex(Index))
    {
        R.Component = Entries[Index].Component.Get();
        R.Actor = R.Component ? R.Component->GetOwner() : nullptr;
    }
    return R;
}

FPickcubeHit UPickcubeWorldSubsystem::PickAt(FVector Location, FRotator Orientation, double PickDistance)
{
    if (!EnsureScene()) return FPickcubeHit();
    const pickcube_ue::Convention C = Conv();
    PickcubeCursorDesc Desc = pickcube_cursor_desc_default();
    Desc.pick_distance = C.distance_to_world(PickDistance);
    const pickcube_ue::Quat Q = C.rotation_to_world(pickcube_ue::from_xyzw(Orientation.Quaternion()));
    Desc.orientation = PickcubeQuatd{Q.x, Q.y, Q.z, Q.w};
    PickcubeStatus S = pickcube_cursor_set_desc(Cursor, &Desc);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("set_desc"), S); return FPickcubeHit(); }
    const Vec3 P = C.point_to_world(pickcube_ue::from_xyz(Location));
    PickcubeHit H;
    S = pickcube_cursor_pick(Cursor, Scene, PickcubeVec3d{P.x, P.y, P.z}, &H);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("pick"), S); return FPickcubeHit(); }
    return ConvertHit(H);
}

FPickcubeHit UPickcubeWorldSubsystem::PickRay(FVector Origin, FVector Direction, double PickDistance, double MaxDistance)
{
    if (!EnsureScene()) return FPickcubeHit();
    const pickcube_ue::Convention C = Conv();
    PickcubeCursorDesc Desc = pickcube_cursor_desc_default();
    Desc.pick_distance = C.distance_to_world(PickDistance);
    PickcubeStatus S = pickcube_cursor_set_desc(Cursor, &Desc);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("set_desc"), S); return FPickcubeHit(); }
    const Vec3 O = C.point_to_world(pickcube_ue::from_xyz(Origin));
    const Vec3 D = C.direction_to_world(pickcube_ue::from_xyz(Direction));
    PickcubeRay Ray{{O.x, O.y, O.z}, {D.x, D.y, D.z}, C.distance_to_world(MaxDistance)};
    PickcubeHit H;
    S = pickcube_cursor_pick_ray(Cursor, Scene, &Ray, &H);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("pick_ray"), S); return FPickcubeHit(); }
    return ConvertHit(H);
}

FPickcubeHit UPickcubeWorldSubsystem::Raycast(FVector Origin, FVector Direction, double MaxDistance)
{
    if (!EnsureScene()) return FPickcubeHit();
    const pickcube_ue::Convention C = Conv();
    const Vec3 O = C.point_to_world(pickcube_ue::from_xyz(Origin));
    const Vec3 D = C.direction_to_world(pickcube_ue::from_xyz(Direction));
    PickcubeRay Ray{{O.x, O.y, O.z}, {D.x, D.y, D.z}, C.distance_to_world(MaxDistance)};
    PickcubeHit H;
    const PickcubeStatus S = pickcube_cursor_raycast(Cursor, Scene, &Ray, &H);
    if (S != PICKCUBE_OK) { LogFailure(TEXT("raycast"), S); return FPickcubeHit(); }
    return ConvertHit(H);
}

FPickcubeSnapResult UPickcubeWorldSubsystem::SnapAt(FVector Location, double Tolerance, int32 Modes)
{
    FPickcubeSnapResult R;
    if (!EnsureScene()) return R;
    const pickcube_ue::Convention C = Conv();
    PickcubeSnapDesc Desc = pickcube_snap_desc_default();
    Desc.tolerance = C.distance_to_world(Tolerance);
    Desc.modes = static_cast<uint32>(Modes);
    const Vec3 P = C.point_to_world(pickcube_ue::from_xyz(Location));
    PickcubeSnap S;
    PickcubeStatus St = pickcube_cursor_snap(Cursor, Scene, PickcubeVec3d{P.x, P.y, P.z}, &Desc, &S);
    if (St != PICKCUBE_OK) { LogFailure(TEXT("snap"), St); return R; }
    if (S.mode == PICKCUBE_SNAP_NONE) return R;
    auto Back = [&C](const PickcubeVec3d& V) { return pickcube_ue::to_xyz<FVector>(C.point_from_world(Vec3{V.x, V.y, V.z})); };
    R.bSnapped = true;
    R.Mode = static_cast<int32>(S.mode);
    R.Location = Back(S.point);
    R.Distance = C.distance_from_world(S.distance);
    if (S.hit_count > 0) R.Hit = ConvertHit(S.hits[0]);
    R.GuideKind = static_cast<int32>(S.guide_kind);
    R.GuideFrom = Back(S.guide_from);
    R.GuideTo = Back(S.guide_to);
    R.GuideCentre = Back(S.guide_centre);
    R.GuideNormal = pickcube_ue::to_xyz<FVector>(C.normal_from_world(Vec3{S.guide_normal.x, S.guide_normal.y, S.guide_normal.z}));
    R.GuideRadius = C.distance_from_world(S.guide_radius);
    return R;
}

FString UPickcubeWorldSubsystem::LastErrorMessage()
{
    return UTF8_TO_TCHAR(pickcube_last_error_message());
}
