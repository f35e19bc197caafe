#pragma once

#include "CoreMinimal.h"
#include "Subsystems/WorldSubsystem.h"
#include "PickcubeConversions.h"
#include "PickcubeWorldSubsystem.generated.h"

class UStaticMesh;
class UStaticMeshComponent;
struct PickcubeScene;
struct PickcubeCursor;
struct PickcubeHit;

UENUM(BlueprintType)
enum class EPickcubeEntityKind : uint8
{
    None,
    Vertex,
    Edge,
    Face,
    Interior
};

UENUM(BlueprintType)
enum class EPickcubeWorldConvention : uint8
{
    /** Keep Unreal's world (cm, Z up, left-handed): no conversion. */
    Unreal,
    /** Unity's world: metres, Y up, left-handed. */
    LeftHandedYUpMetres,
    /** glTF / OpenGL: metres, Y up, right-handed. */
    RightHandedYUpMetres,
    /** Blender / CAD: metres, Z up, right-handed. */
    RightHandedZUpMetres
};

/** A pick result in Unreal's world (cm), with the actor and component that were hit. */
USTRUCT(BlueprintType)
struct FPickcubeHit
{
    GENERATED_BODY()

    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") EPickcubeEntityKind Kind = EPickcubeEntityKind::None;
    /** Vertex: position index; edge: polyline index; face: face id. */
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") int32 Element = 0;
    /** Face: input triangle; otherwise -1. */
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") int32 Triangle = -1;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") TObjectPtr<AActor> Actor = nullptr;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") TObjectPtr<UStaticMeshComponent> Component = nullptr;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector Location = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector Normal = FVector::ZeroVector;
    /** Centimetres from the cursor. */
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") double Distance = 0;
};

/** A snap result in Unreal's world. */
USTRUCT(BlueprintType)
struct FPickcubeSnapResult
{
    GENERATED_BODY()

    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") bool bSnapped = false;
    /** One PICKCUBE_SNAP_* flag (1 endpoint, 2 midpoint, 4 center, ...). */
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") int32 Mode = 0;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector Location = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") double Distance = 0;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FPickcubeHit Hit;
    /** 0 none, 1 line (GuideFrom - GuideTo), 2 circle (GuideCentre, GuideNormal, GuideRadius). */
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") int32 GuideKind = 0;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector GuideFrom = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector GuideTo = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector GuideCentre = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") FVector GuideNormal = FVector::ZeroVector;
    UPROPERTY(BlueprintReadOnly, Category = "Pickcube") double GuideRadius = 0;
};

/**
 * One pickcube scene per world. Register actors (their static mesh components' LOD 0 render
 * data is uploaded once per mesh); the subsystem follows their transforms every tick and
 * commits; pick and snap from Blueprints at a world location (a VR hand) or along a ray.
 * All inputs and outputs are Unreal world space (cm); the scene itself is kept in
 * `Convention` (Unreal by default: no conversion). See PickcubeConversions.h.
 */
UCLASS()
class PICKCUBE_API UPickcubeWorldSubsystem : public UTickableWorldSubsystem
{
    GENERATED_BODY()

public:
    virtual void Initialize(FSubsystemCollectionBase& Collection) override;
    virtual void Deinitialize() override;
    virtual void Tick(float DeltaTime) override;
    virtual TStatId GetStatId() const override;

    /** Set before registering anything. */
    UPROPERTY(EditAnywhere, BlueprintReadWrite, Category = "Pickcube")
    EPickcubeWorldConvention Convention = EPickcubeWorldConvention::Unreal;

    /** Adds every static mesh component of the actor; returns how many were added. */
    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    int32 RegisterActor(AActor* Actor);

    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    void UnregisterActor(AActor* Actor);

    /** The best vertex, edge or face within PickDistance (cm) of Location, in a cube oriented
     *  by Orientation (a VR hand's rotation). */
    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    FPickcubeHit PickAt(FVector Location, FRotator Orientation, double PickDistance = 2.0);

    /** Mouse picking: along a ray (e.g. from DeprojectScreenPositionToWorld). */
    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    FPickcubeHit PickRay(FVector Origin, FVector Direction, double PickDistance = 2.0, double MaxDistance = 1.0e7);

    /** The first surface along a ray, no pick region (Distance: along the ray, cm). */
    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    FPickcubeHit Raycast(FVector Origin, FVector Direction, double MaxDistance = 1.0e7);

    /** Snaps at Location within Tolerance (cm): endpoints, midpoints, centres, intersections... */
    UFUNCTION(BlueprintCallable, Category = "Pickcube")
    FPickcubeSnapResult SnapAt(FVector Location, double Tolerance = 3.0, int32 Modes = 16383);

    /** The last error message of the library on this thread ("" if none). */
    UFUNCTION(BlueprintPure, Category = "Pickcube")
    static FString LastErrorMessage();

private:
    struct FEntry
    {
        TWeakObjectPtr<UStaticMeshComponent> Component;
        uint64 Object = 0;
        FTransform LastTransform;
    };

    pickcube_ue::Convention Conv() const;
    bool EnsureScene();
    uint64 MeshFor(UStaticMeshComponent* Component);
    void ToWorldMatrix(const FTransform& T, double Out[16]) const;
    FPickcubeHit ConvertHit(const PickcubeHit& H) const;

    PickcubeScene* Scene = nullptr;
    PickcubeCursor* Cursor = nullptr;
    TMap<TWeakObjectPtr<UStaticMesh>, uint64> Meshes;
    TArray<FEntry> Entries;  // user_data = index + 1
    bool bDirty = false;
};
