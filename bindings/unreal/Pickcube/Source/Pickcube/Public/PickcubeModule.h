#pragma once

#include "CoreMinimal.h"
#include "Modules/ModuleManager.h"

/** Loads the pickcube shared library where it is one (Win64, Mac) and checks that the
 *  loaded library matches the header it was compiled against. */
class FPickcubeModule : public IModuleInterface
{
public:
    virtual void StartupModule() override;
    virtual void ShutdownModule() override;

    /** False when the library could not be loaded or its major version differs. */
    static bool IsAvailable();

private:
    void* LibraryHandle = nullptr;
};
